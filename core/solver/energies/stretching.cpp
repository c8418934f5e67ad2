#include "core/solver/energies/energies.h"

#include <cmath>
#include <limits>

namespace cw::core::energy {

double stretching(const Vector3d& xa, const Vector3d& xb, double s, double restLength, double mu,
                  Derivatives<7>* d) {
  const Vector3d e = xb - xa;
  const double r = e.norm();
  if (!(s > 0) || !(r > 0)) return std::numeric_limits<double>::infinity();
  const double sl = s * restLength;
  const double value = mu * (r - sl) * (r - sl) / (2.0 * sl);
  if (!d) return value;

  const double fr = mu * (r / sl - 1.0);
  const double fs = 0.5 * mu * (restLength - r * r / (s * sl));
  const double frr = mu / sl;
  const double frs = -mu * r / (s * sl);
  const double fss = mu * r * r / (s * s * sl);
  const Vector3d u = e / r;
  const Eigen::Matrix3d Hr = (Eigen::Matrix3d::Identity() - u * u.transpose()) / r;
  const Eigen::Matrix3d Hxx = frr * u * u.transpose() + fr * Hr;  // d2E / dxb2
  d->gradient << -fr * u, fr * u, fs;
  d->hessian.setZero();
  d->hessian.block<3, 3>(0, 0) = Hxx;
  d->hessian.block<3, 3>(3, 3) = Hxx;
  d->hessian.block<3, 3>(0, 3) = -Hxx;
  d->hessian.block<3, 3>(3, 0) = -Hxx;
  d->hessian.block<3, 1>(0, 6) = -frs * u;
  d->hessian.block<3, 1>(3, 6) = frs * u;
  d->hessian.block<1, 3>(6, 0) = -frs * u.transpose();
  d->hessian.block<1, 3>(6, 3) = frs * u.transpose();
  d->hessian(6, 6) = fss;
  return value;
}

}  // namespace cw::core::energy
