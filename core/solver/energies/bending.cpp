#include "core/solver/energies/block_map.h"

#include <cmath>
#include <limits>

namespace cw::core::energy {
namespace {

using Eigen::Matrix3d;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Denominator of eq. 2, |e0||e1| (1 + cos phi); zero (infinite curvature) when the edges
// point in opposite directions.
bool curvatureDefined(double l0, double l1, double denom) {
  return l0 > 0 && l1 > 0 && denom > 1e-14 * l0 * l1;
}

}  // namespace

double projectedCurvature(const Vector3d& x0, const Vector3d& x1, const Vector3d& x2, const Vector3d& n) {
  const Vector3d e0 = x1 - x0, e1 = x2 - x1;
  const double l0 = e0.norm(), l1 = e1.norm();
  const double denom = l0 * l1 + e0.dot(e1);
  if (!curvatureDefined(l0, l1, denom)) return kInf;
  return 2.0 * n.dot(e0.cross(e1)) / denom;
}

double bendingInEdges(const Vector3d& x0, const Vector3d& x1, const Vector3d& x2, const Vector3d& n, double restKappa,
                      double restLength, double mu, Derivatives<9>* d) {
  const Vector3d e0 = x1 - x0, e1 = x2 - x1;
  const double l0 = e0.norm(), l1 = e1.norm();
  const double D = l0 * l1 + e0.dot(e1);
  if (!curvatureDefined(l0, l1, D)) return kInf;
  const Vector3d cr = e0.cross(e1);
  const double N = 2.0 * n.dot(cr);
  const double k = N / D;
  const double r = k - restKappa;
  const double value = mu * r * r / restLength;
  if (!d) return value;

  // k = N / D in the variables y = (e0, e1, n).
  Vec9 gN, gD;
  gN << 2.0 * e1.cross(n), 2.0 * n.cross(e0), 2.0 * cr;
  const Vector3d u0 = e0 / l0, u1 = e1 / l1;
  gD << l1 * u0 + e1, l0 * u1 + e0, Vector3d::Zero();
  // Hy = c (gk gk^T + r Hk) with Hk = HN / D - (gN gD^T + gD gN^T) / D^2 + 2 N gD gD^T / D^3
  // - N HD / D^2. N = 2 det(e0, e1, n) is trilinear (HN has only mixed blocks, skew matrices)
  // and D does not depend on n, so the blocks are written out one by one; Eigen would make a
  // temporary of every outer product.
  const double c = 2.0 * mu / restLength;
  const double iD = 1.0 / D, iD2 = iD * iD, k2 = 2.0 * N * iD2 * iD, kD = N * iD2;
  const Vec9 gk = gN / D - (N / (D * D)) * gD;
  d->gradient = c * r * gk;
  Mat9& Hy = d->hessian;
  const double cr_ = c * r;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i)
      Hy(i, j) = c * gk(i) * gk(j) + cr_ * (k2 * gD(i) * gD(j) - (gN(i) * gD(j) + gD(i) * gN(j)) * iD2);
  const Matrix3d I = Matrix3d::Identity();
  // Lower-triangle blocks: (e0, e0), (e1, e0), (e1, e1), (n, e0), (n, e1); HN (e0, e1) = -2 [n]x,
  // (e0, n) = 2 [e1]x, (e1, n) = -2 [e0]x; HD (e0, e0), (e1, e1) and (e0, e1) = u0 u1^T + I.
  Hy.block<3, 3>(0, 0) -= cr_ * kD * (l1 / l0) * (I - u0 * u0.transpose());
  Hy.block<3, 3>(3, 3) -= cr_ * kD * (l0 / l1) * (I - u1 * u1.transpose());
  Hy.block<3, 3>(3, 0) += cr_ * (iD * 2.0 * skew(n) - kD * (u1 * u0.transpose() + I));
  Hy.block<3, 3>(6, 0) += cr_ * iD * -2.0 * skew(e1);
  Hy.block<3, 3>(6, 3) += cr_ * iD * 2.0 * skew(e0);
  // The blocks above the diagonal from those below.
  for (int j = 0; j < 9; ++j)
    for (int i = j + 1; i < 9; ++i) Hy(j, i) = Hy(i, j);
  return value;
}

double bending(const Vector3d& x0, const Vector3d& x1, const Vector3d& x2, const Vector3d& n, double restKappa,
               double restLength, double mu, Derivatives<12>* d) {
  if (!d) return bendingInEdges(x0, x1, x2, n, restKappa, restLength, mu, nullptr);
  Derivatives<9> dy;
  const double value = bendingInEdges(x0, x1, x2, n, restKappa, restLength, mu, &dy);
  if (!std::isfinite(value)) return value;
  // e0 = x1 - x0, e1 = x2 - x1, n: map to (x0, x1, x2, n).
  static constexpr double C[3][4] = {{-1, 1, 0, 0}, {0, -1, 1, 0}, {0, 0, 0, 1}};
  pullBack<3, 4>(dy.gradient, dy.hessian, C, d);
  return value;
}

}  // namespace cw::core::energy
