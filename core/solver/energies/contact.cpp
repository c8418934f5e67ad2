#include "core/solver/energies/block_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::core::energy {

using Eigen::Matrix3d;

double contact(const Vector3d& a0, const Vector3d& a1, double wa, double La, const Vector3d& b0,
               const Vector3d& b1, double wb, double Lb, double mu, Derivatives<14>* d, bool gaussNewton) {
  const Vector3d ea = a1 - a0, eb = b1 - b0;
  const Vector3d delta = (a0 + wa * ea) - (b0 + wb * eb);
  const double value = 0.5 * mu * delta.squaredNorm();
  if (!d) return value;
  // delta = sum_k c_k x_k; d delta / dtA = ea / La, d delta / dtB = -eb / Lb.
  const double c[4] = {1.0 - wa, wa, -(1.0 - wb), -wb};
  const Vector3d dA = ea / La, dB = -eb / Lb;
  const Matrix3d I = Matrix3d::Identity();
  d->hessian.setZero();
  for (int k = 0; k < 4; ++k) {
    d->gradient.segment<3>(3 * k) = mu * c[k] * delta;
    for (int l = 0; l < 4; ++l) d->hessian.block<3, 3>(3 * k, 3 * l) = mu * c[k] * c[l] * I;
    d->hessian.block<3, 1>(3 * k, 12) = mu * c[k] * dA;
    d->hessian.block<3, 1>(3 * k, 13) = mu * c[k] * dB;
  }
  // Second derivatives of delta: d2 delta / (dtA da1) = I / La = -d2 delta / (dtA da0), and
  // d2 delta / (dtB db1) = -I / Lb = -d2 delta / (dtB db0). Gauss-Newton leaves them out.
  if (!gaussNewton) {
    d->hessian.block<3, 1>(0, 12) += -mu * delta / La;
    d->hessian.block<3, 1>(3, 12) += mu * delta / La;
    d->hessian.block<3, 1>(6, 13) += mu * delta / Lb;
    d->hessian.block<3, 1>(9, 13) += -mu * delta / Lb;
  }
  d->hessian.block<2, 12>(12, 0) = d->hessian.block<12, 2>(0, 12).transpose();
  d->gradient(12) = mu * delta.dot(dA);
  d->gradient(13) = mu * delta.dot(dB);
  d->hessian(12, 12) = mu * dA.squaredNorm();
  d->hessian(13, 13) = mu * dB.squaredNorm();
  d->hessian(12, 13) = d->hessian(13, 12) = mu * dA.dot(dB);
  return value;
}

double angleBetween(const Vector3d& a, const Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

double tangentAngle(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1, double alpha,
                    double mu, Derivatives<12>* d) {
  const Vector3d a = a1 - a0, b = b1 - b0;
  const double la = a.norm(), lb = b.norm();
  if (!(la > 0) || !(lb > 0)) return std::numeric_limits<double>::infinity();
  const double theta = angleBetween(a, b);
  const double value = mu * (theta - alpha) * (theta - alpha);
  if (!d) return value;

  // theta = acos(C) with C = a^ . b^.
  const Vector3d ua = a / la, ub = b / lb;
  const double C = ua.dot(ub);
  const double S = std::max(ua.cross(ub).norm(), 1e-9);
  const Matrix3d I = Matrix3d::Identity();
  Eigen::Matrix<double, 6, 1> gC;
  const Vector3d ga = (ub - C * ua) / la, gb = (ua - C * ub) / lb;
  gC << ga, gb;
  Eigen::Matrix<double, 6, 6> HC;
  HC.block<3, 3>(0, 0) =
      (-(ua * ub.transpose() + ub * ua.transpose()) + 3.0 * C * ua * ua.transpose() - C * I) / (la * la);
  HC.block<3, 3>(3, 3) =
      (-(ub * ua.transpose() + ua * ub.transpose()) + 3.0 * C * ub * ub.transpose() - C * I) / (lb * lb);
  HC.block<3, 3>(0, 3) = ((I - ub * ub.transpose()) / lb - ua * gb.transpose()) / la;
  HC.block<3, 3>(3, 0) = HC.block<3, 3>(0, 3).transpose();
  const double t1 = -1.0 / S, t2 = -C / (S * S * S);
  const Eigen::Matrix<double, 6, 1> gt = t1 * gC;
  const Eigen::Matrix<double, 6, 6> Ht = t2 * gC * gC.transpose() + t1 * HC;
  const double r = theta - alpha;
  const Eigen::Matrix<double, 6, 1> g = 2.0 * mu * r * gt;
  const Eigen::Matrix<double, 6, 6> H = 2.0 * mu * (gt * gt.transpose() + r * Ht);
  // a = a1 - a0, b = b1 - b0.
  static constexpr double map[2][4] = {{-1, 1, 0, 0}, {0, 0, -1, 1}};
  pullBack<2, 4>(g, H, map, d);
  return value;
}

}  // namespace cw::core::energy
