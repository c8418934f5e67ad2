#pragma once
// Internal to core/surface: quartic Bezier triangles, the fast form of Loop's regular patches.
// A quartic box-spline patch is a quartic polynomial on its sub-triangle, so 15 Bezier points
// (computed once per patch) reproduce it exactly, and de Casteljau evaluation of position and
// all derivatives costs about a quarter of evaluating the 12 box-spline basis functions.
#include <Eigen/Core>

#include <array>

namespace cw::core::detail {

/** Bezier points b_ijk (i + j + k = 4, i the exponent of s, j of t) at index bezierIndex(i, j). */
constexpr int bezierIndex(int i, int j) { return j * 5 - j * (j - 1) / 2 + i; }
constexpr int kBezierPoints = 15;

/** The lattice (i / 4, j / 4) of the 15 points, in bezierIndex order. */
std::array<Eigen::Vector2d, kBezierPoints> bezierLattice();
/** Inverse of the matrix of the 15 Bernstein polynomials at the lattice: Bezier points from
 *  values at the lattice. */
const Eigen::Matrix<double, kBezierPoints, kBezierPoints>& bernsteinLatticeInverse();

struct BezierDerivatives {
  Eigen::Vector3d x, xs, xt, xss, xst, xtt;
};
/** Position and derivatives with respect to (s, t) at (s, t) by de Casteljau's algorithm. */
void evaluateQuarticBezier(const Eigen::Vector3d* b, double s, double t, BezierDerivatives& out);
/** Position only. */
Eigen::Vector3d quarticBezierPosition(const Eigen::Vector3d* b, double s, double t);

}  // namespace cw::core::detail
