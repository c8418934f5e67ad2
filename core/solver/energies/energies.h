#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

/** The energies of section 3 of the seed paper, each a function of a few 3D vertex positions
 *  (and, where they enter, the surface normal at a vertex, the curve scale s and curve
 *  parameters t). Each returns its value and, when `d` is given, the exact gradient and Hessian
 *  with respect to its variables, in the order the function documents. The chain rule to the
 *  parametric degrees of freedom is applied once, in the assembly (core/solver/assembly.h).
 *
 *  A configuration where an energy is undefined (infinite barrier, degenerate edges, s <= 0)
 *  gives +infinity and leaves `d` untouched; the line search rejects it. */
namespace cw::core::energy {

template <int N>
struct Derivatives {
  Eigen::Matrix<double, N, 1> gradient;
  Eigen::Matrix<double, N, N> hessian;
};

using Eigen::Vector3d;

/** Eq. 2-3 at one vertex: mu (kappa . n - restKappa)^2 / restLength with the curvature binormal
 *  kappa = 2 e0 x e1 / (|e0||e1| + e0 . e1), e0 = x1 - x0, e1 = x2 - x1. n is taken as an
 *  independent variable (its dependence on the vertex's surface position enters in the chain
 *  rule). Variables: x0, x1, x2, n (12). Scale invariant. */
double bending(const Vector3d& x0, const Vector3d& x1, const Vector3d& x2, const Vector3d& n, double restKappa,
               double restLength, double mu, Derivatives<12>* d);

/** bending() with derivatives in its own variables y = (e0, e1, n) (9), e0 = x1 - x0,
 *  e1 = x2 - x1: what the assembly takes directly (HessianAssembler::addBending). */
double bendingInEdges(const Vector3d& x0, const Vector3d& x1, const Vector3d& x2, const Vector3d& n, double restKappa,
                      double restLength, double mu, Derivatives<9>* d);

/** The discrete geodesic curvature kappa . n of eq. 3 (for tests and reports). */
double projectedCurvature(const Vector3d& x0, const Vector3d& x1, const Vector3d& x2, const Vector3d& n);

/** Eq. 4 for one edge: mu / 2 ((|e| - s L) / (s L))^2 s L = mu (|e| - s L)^2 / (2 s L) with
 *  e = xb - xa and L the rest length. (The paper's printed eq. 4 lost the s; the text says the
 *  rest lengths are scaled by s.) Variables: xa, xb, s (7). */
double stretching(const Vector3d& xa, const Vector3d& xb, double s, double restLength, double mu,
                  Derivatives<7>* d);

/** stretching() as functions of r = |xb - xa| and s, for the assembly's shortcut
 *  (HessianAssembler::addStretching): f and its derivatives fr, fs, frr, frs, fss, and the unit
 *  edge direction u. The derivatives in (xa, xb, s) follow from them: dr/dxb = u = -dr/dxa,
 *  d2r/dxb2 = (I - u u^T) / r. */
struct StretchingParts {
  double value = 0, fr = 0, fs = 0, frr = 0, frs = 0, fss = 0, r = 0;
  Vector3d u = Vector3d::Zero();
};
/** False (and `parts` untouched) where stretching() is infinite. */
bool stretchingParts(const Vector3d& xa, const Vector3d& xb, double s, double restLength, double mu,
                     StretchingParts& parts);

/** Eq. 5, the truncated log barrier on x = (d - dMin) / (dMax - dMin):
 *  mu (-ln x - x^2 / 2 + 2 x - 3 / 2) for 0 < x < 1, 0 for x >= 1, +inf for x <= 0. It is C2
 *  at x = 1. Returns b(x), b'(x) and b''(x) with respect to d. */
struct BarrierValue {
  double value = 0.0, first = 0.0, second = 0.0;
};
BarrierValue barrierOfDistance(double dist, double dMin, double dMax, double mu);

/** Eq. 5 between edge (p0, p1) of one curve and edge (q0, q1) of another, with d the distance
 *  between the two segments (point-point, point-edge or edge-edge, whichever is closest; C1
 *  where the case changes). Variables: p0, p1, q0, q1 (12). */
double barrier(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0, const Vector3d& q1, double dMin,
               double dMax, double mu, Derivatives<12>* d);

/** Eq. 6: mu / 2 |c_a - c_b|^2 with c_a = a0 + wa (a1 - a0) the point at parameter tA on
 *  edge (a0, a1) of rest length La (so dc_a / dtA = (a1 - a0) / La), likewise for b.
 *  Variables: a0, a1, b0, b1, tA, tB (14). With gaussNewton the Hessian is mu D^T D (D the
 *  Jacobian of c_a - c_b): the exact one without the terms proportional to c_a - c_b, which
 *  make it indefinite in the sliding parameters while the spring is open. */
double contact(const Vector3d& a0, const Vector3d& a1, double wa, double La, const Vector3d& b0,
               const Vector3d& b1, double wb, double Lb, double mu, Derivatives<14>* d, bool gaussNewton = false);

/** Eq. 7: mu (angle(a1 - a0, b1 - b0) - alpha)^2, angle in [0, pi]. Variables: a0, a1, b0, b1
 *  (12). The angle is not differentiable where the edges are parallel or antiparallel; there
 *  the derivatives are those of the nearest smooth branch with sin(angle) floored at 1e-9. */
double tangentAngle(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1, double alpha,
                    double mu, Derivatives<12>* d);

/** The angle between two vectors in [0, pi] (atan2 form, accurate near 0 and pi). */
double angleBetween(const Vector3d& a, const Vector3d& b);

/** Eq. 8: mu / 2 |a0 + w (a1 - a0) - target|^2. Variables: a0, a1 (6). */
double pull(const Vector3d& a0, const Vector3d& a1, double w, const Vector3d& target, double mu, Derivatives<6>* d);

/** Eq. 9: mu / 2 (s - target)^2. Variable: s. */
double scaleTarget(double s, double target, double mu, Derivatives<1>* d);

/** Skew matrix [a]_x with [a]_x b = a x b. */
inline Eigen::Matrix3d skew(const Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

}  // namespace cw::core::energy
