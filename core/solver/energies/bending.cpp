#include "core/solver/energies/energies.h"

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

double bending(const Vector3d& x0, const Vector3d& x1, const Vector3d& x2, const Vector3d& n, double restKappa,
               double restLength, double mu, Derivatives<12>* d) {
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
  Mat9 HN = Mat9::Zero(), HD = Mat9::Zero();
  // N = 2 det(e0, e1, n) is trilinear: only mixed blocks.
  HN.block<3, 3>(0, 3) = -2.0 * skew(n);
  HN.block<3, 3>(0, 6) = 2.0 * skew(e1);
  HN.block<3, 3>(3, 6) = -2.0 * skew(e0);
  HN.block<3, 3>(3, 0) = HN.block<3, 3>(0, 3).transpose();
  HN.block<3, 3>(6, 0) = HN.block<3, 3>(0, 6).transpose();
  HN.block<3, 3>(6, 3) = HN.block<3, 3>(3, 6).transpose();
  const Matrix3d I = Matrix3d::Identity();
  HD.block<3, 3>(0, 0) = (l1 / l0) * (I - u0 * u0.transpose());
  HD.block<3, 3>(3, 3) = (l0 / l1) * (I - u1 * u1.transpose());
  HD.block<3, 3>(0, 3) = u0 * u1.transpose() + I;
  HD.block<3, 3>(3, 0) = HD.block<3, 3>(0, 3).transpose();
  const Vec9 gk = gN / D - (N / (D * D)) * gD;
  const Mat9 Hk = HN / D - (gN * gD.transpose() + gD * gN.transpose()) / (D * D) +
                  (2.0 * N / (D * D * D)) * gD * gD.transpose() - (N / (D * D)) * HD;
  const double c = 2.0 * mu / restLength;
  const Vec9 gy = c * r * gk;
  const Mat9 Hy = c * (gk * gk.transpose() + r * Hk);

  // e0 = x1 - x0, e1 = x2 - x1: map to (x0, x1, x2, n).
  Eigen::Matrix<double, 9, 12> T = Eigen::Matrix<double, 9, 12>::Zero();
  T.block<3, 3>(0, 0) = -I;
  T.block<3, 3>(0, 3) = I;
  T.block<3, 3>(3, 3) = -I;
  T.block<3, 3>(3, 6) = I;
  T.block<3, 3>(6, 9) = I;
  d->gradient = T.transpose() * gy;
  d->hessian = T.transpose() * Hy * T;
  return value;
}

}  // namespace cw::core::energy
