#pragma once
// Adding a drawn stroke to a sketch (seed paper 001_*, sections 3.1 and 3.2): where the stroke
// passes near existing curves it is woven into them, passing exactly through estimated
// intersection points on them, and the sketch records the new connections.
#include "core/sketch/sketch.h"
#include "core/sketch/sketch_stroke.h"

#include <optional>
#include <vector>

namespace cw::core {

struct StrokeOptions {
  /** Curves the stroke passes closer than this (model units) are woven in; 0 weaves nothing.
   *  The workstation turns its pixel threshold into this at the stroke's depth. */
  double weaveDistance = 0;
  /** Draw symmetric about this plane: a stroke across it is averaged with its own mirror
   *  image; two strokes on either side (addSymmetricPair) become exact mirror images. */
  std::optional<Plane> symmetry;
  double fitTolerance = kStrokeFitTolerance;
  /** How far a stroke point may be off by the input alone (model units; the workstation: a
   *  pixel at the stroke's depth): the fit does not follow it. */
  double pointerNoise = 0;
};

/** The weave distance the CLI uses when none is given: this share of the stroke's extent. */
inline constexpr double kDefaultWeaveFraction = 0.03;
/** kDefaultWeaveFraction of the stroke's bounding-box diagonal (its finite points). */
double defaultWeaveDistance(const std::vector<Eigen::Vector3d>& stroke);

/** Where a stroke passes near a curve: the curve's parameter and point, the stroke's arc
 *  fraction, and their distance. */
struct StrokeCrossing {
  int curve = -1;
  double t = 0;
  double u = 0;
  double distance = 0;
  Eigen::Vector3d point{0, 0, 0};
};

/** Every place the stroke passes within `weaveDistance` of a curve (one per pass), by arc
 *  fraction along the stroke. */
std::vector<StrokeCrossing> findCrossings(const Sketch& sketch, const PreparedStroke& stroke, double weaveDistance);

struct StrokeResult {
  Sketch sketch;
  std::vector<int> added;      ///< the new curves
  std::vector<int> wovenInto;  ///< existing curves a new curve connects to, ascending
  double deviation = 0;        ///< the new curves' largest distance from their strokes' points
};

/** The sketch with the stroke added (see StrokeOptions). Throws InputError, the sketch
 *  unchanged, for a bad stroke (non-finite, fewer than two distinct points), a stroke that
 *  does not cross the plane of symmetry, or a weave that would fold the curve back. */
StrokeResult addStroke(const Sketch& sketch, const std::vector<Eigen::Vector3d>& stroke, const StrokeOptions& options);

/** Two strokes drawn on either side of options.symmetry become two curves that are exact
 *  mirror images: each is the average of one stroke and the other's mirror image. */
StrokeResult addSymmetricPair(const Sketch& sketch, const std::vector<Eigen::Vector3d>& first,
                              const std::vector<Eigen::Vector3d>& second, const StrokeOptions& options);

/** Whether the stroke's points lie on both sides of the plane. */
bool strokeCrosses(const std::vector<Eigen::Vector3d>& stroke, const Plane& plane);

// Symmetry and mirrors (sketch_symmetry.cpp).
/** The stroke averaged with its own mirror image: exactly symmetric, crossing the plane. */
PreparedStroke symmetricStroke(const PreparedStroke& stroke, const Plane& plane);
/** The curve made exactly symmetric to itself (control points averaged with the mirror
 *  images of their counterparts). */
SketchCurve symmetrizedCurve(const SketchCurve& curve, const Plane& plane);
/** The curve's mirror image (same parameterisation). */
SketchCurve mirroredCurve(const SketchCurve& curve, const Plane& plane);
/** `count` points spaced evenly by arc length along a polyline (around it when closed). */
std::vector<Eigen::Vector3d> resampleByArc(const std::vector<Eigen::Vector3d>& points, bool closed, int count);

}  // namespace cw::core
