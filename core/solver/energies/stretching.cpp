#include "core/solver/energies/energies.h"

#include <cmath>
#include <limits>

namespace cw::core::energy {

bool stretchingParts(const Vector3d& xa, const Vector3d& xb, double s, double restLength, double mu,
                     StretchingParts& p) {
  const Vector3d e = xb - xa;
  const double r = e.norm();
  if (!(s > 0) || !(r > 0)) return false;
  const double sl = s * restLength;
  p.value = mu * (r - sl) * (r - sl) / (2.0 * sl);
  p.fr = mu * (r / sl - 1.0);
  p.fs = 0.5 * mu * (restLength - r * r / (s * sl));
  p.frr = mu / sl;
  p.frs = -mu * r / (s * sl);
  p.fss = mu * r * r / (s * s * sl);
  p.r = r;
  p.u = e / r;
  return true;
}

double stretching(const Vector3d& xa, const Vector3d& xb, double s, double restLength, double mu,
                  Derivatives<7>* d) {
  StretchingParts p;
  if (!stretchingParts(xa, xb, s, restLength, mu, p)) return std::numeric_limits<double>::infinity();
  if (!d) return p.value;
  const Vector3d& u = p.u;
  const Eigen::Matrix3d Hr = (Eigen::Matrix3d::Identity() - u * u.transpose()) / p.r;
  const Eigen::Matrix3d Hxx = p.frr * u * u.transpose() + p.fr * Hr;  // d2E / dxb2
  d->gradient << -p.fr * u, p.fr * u, p.fs;
  d->hessian.setZero();
  d->hessian.block<3, 3>(0, 0) = Hxx;
  d->hessian.block<3, 3>(3, 3) = Hxx;
  d->hessian.block<3, 3>(0, 3) = -Hxx;
  d->hessian.block<3, 3>(3, 0) = -Hxx;
  d->hessian.block<3, 1>(0, 6) = -p.frs * u;
  d->hessian.block<3, 1>(3, 6) = p.frs * u;
  d->hessian.block<1, 3>(6, 0) = -p.frs * u.transpose();
  d->hessian.block<1, 3>(6, 3) = p.frs * u.transpose();
  d->hessian(6, 6) = p.fss;
  return p.value;
}

}  // namespace cw::core::energy
