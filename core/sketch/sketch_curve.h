#pragma once
// The space curves of a sketch (seed paper 001_*, section 3.1): uniform cubic B-splines.
// An open curve has a clamped uniform knot vector (0,0,0,0,1,...,m,m,m,m), so it starts and
// ends at its first and last control points; a closed curve is periodic. A curve's parameter
// t runs over [0, parameterEnd()], one unit per knot span.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace cw::core {

/** The fewest control points of an open and of a closed curve. */
inline constexpr int kMinOpenControlPoints = 4;
inline constexpr int kMinClosedControlPoints = 3;
/** The most control points a sketch curve may have: far beyond a drawn curve (at most about
 *  120) refined a few times, and small enough for the dense solves of the fits and tools. */
inline constexpr int kMaxControlPoints = 1024;

struct SketchCurve {
  std::vector<Eigen::Vector3d> control;
  bool closed = false;
  bool operator==(const SketchCurve&) const = default;

  int count() const { return static_cast<int>(control.size()); }
  /** The number of knot spans: n - 3 open, n closed. */
  int spans() const { return closed ? count() : count() - 3; }
  double parameterEnd() const { return spans(); }
  /** The parameter brought into the domain: wrapped when closed, clamped when open. */
  double normalised(double t) const;
  Eigen::Vector3d point(double t) const;
  /** The derivative of order 1 or 2 with respect to t. */
  Eigen::Vector3d derivative(double t, int order) const;
};

/** The (at most four) control points a parameter depends on and their basis weights (or the
 *  weights' derivatives of order `derivative`, 0 to 2). Indices are already wrapped. */
struct BasisRow {
  std::array<int, 4> index{};
  std::array<double, 4> weight{};
};
BasisRow basisAt(int count, bool closed, double t, int derivative = 0);

/** The parameter interval where control point i's basis function is non-zero: [i-3, i+1]
 *  clamped to the domain (open), or the same on the circle (closed, may leave [0, n)). */
std::array<double, 2> supportOf(int count, bool closed, int i);

/** Exact Gram matrix of the basis functions' derivatives of one order (0 to 2):
 *  G(i, j) = integral over the domain of B_i^(d)(t) B_j^(d)(t) dt. */
Eigen::MatrixXd derivativeGram(int count, bool closed, int derivative);

/** `perSpan` points per knot span (and the end point of an open curve). */
std::vector<Eigen::Vector3d> sampleCurve(const SketchCurve& curve, int perSpan);

/** The same curve with twice as many spans: point(t) of the result equals the original's
 *  point(t / 2). Exact up to rounding (the finer spline space contains the coarser one). */
SketchCurve refinedCurve(const SketchCurve& curve);

/** The bending energy, integral of curvature squared over arc length, between two
 *  parameters (by Gauss quadrature on every span). */
double bendingEnergy(const SketchCurve& curve, double t0, double t1);

/** The curve's arc length between two parameters. */
double arcLength(const SketchCurve& curve, double t0, double t1);

/** The parameter of the curve point nearest to `p` (dense samples, then a local refinement),
 *  and its distance. */
struct CurveClosest {
  double t = 0;
  double distance = 0;
};
CurveClosest closestOnCurve(const SketchCurve& curve, const Eigen::Vector3d& p);

}  // namespace cw::core
