#pragma once
// From a drawn stroke to a curve (seed paper 001_*, section 3.1): the stroke's points are
// cleaned, its corners found, and a cubic B-spline with as few control points as keep it
// within a tolerance is fitted to it (the pointer's jitter filtered, a fairness term). A
// stroke with corners becomes one curve per piece between them, joined at the corners, so
// every curve stays a uniform cubic B-spline and the corner stays sharp.
#include "core/sketch/sketch.h"
#include "core/sketch/sketch_fit.h"

#include <vector>

namespace cw::core {

/** A fitted curve stays within this share of the stroke's length of the stroke's points. */
inline constexpr double kStrokeFitTolerance = 0.0015;
/** Most knot spans a drawn curve gets. */
inline constexpr int kMaxStrokeSpans = 120;

struct PreparedStroke {
  std::vector<Eigen::Vector3d> points;  ///< without repeats; a closed stroke does not repeat its start
  std::vector<double> u;                ///< arc-length fraction of each point, in [0, 1]
  double length = 0;                    ///< including the closing segment of a closed stroke
  bool closed = false;
  std::vector<double> corners;          ///< arc-length fractions of sharp corners
};

/** Cleans a stroke: refuses non-finite coordinates and fewer than two distinct points
 *  (InputError naming the problem); drops repeated points; closes it when its end comes back
 *  within `closeDistance` of its start (and it is much longer than that); finds corners. */
PreparedStroke prepareStroke(const std::vector<Eigen::Vector3d>& points, double closeDistance);

/** A stroke of already clean points (no repeats; a closed one not repeating its start). */
PreparedStroke preparedAs(std::vector<Eigen::Vector3d> points, bool closed);

/** The stroke's curve passes through `point` where the stroke is at arc fraction `u`. */
struct StrokeConstraint {
  double u = 0;
  Eigen::Vector3d point{0, 0, 0};
};

struct StrokeFit {
  SketchCurve curve;
  std::vector<double> constraintParams;  ///< the curve parameter of each constraint, in order
  std::vector<double> pointParams;       ///< the curve parameter of each stroke point
  /** Largest distance of the stroke's points, with the pointer's jitter filtered out, from the curve. */
  double deviation = 0;
};

/** The pieces of a stroke between its corners (the stroke itself when it has none); each
 *  piece is open and ends where the next begins. */
std::vector<PreparedStroke> splitAtCorners(const PreparedStroke& stroke);

/** Fits one curve (see above) to the stroke, ignoring its corners, passing exactly through
 *  the constraints: within `tolerance` times the stroke's length, or within twice the
 *  pointer's noise (model units: how far a point may be off, e.g. a pixel) if that is more.
 *  Throws InputError when the constraints cannot all be met. */
StrokeFit fitStroke(const PreparedStroke& stroke, const std::vector<StrokeConstraint>& constraints = {},
                    double tolerance = kStrokeFitTolerance, double pointerNoise = 0);

}  // namespace cw::core
