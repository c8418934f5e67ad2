#include "core/solver/energies/energies.h"

namespace cw::core::energy {

double pull(const Vector3d& a0, const Vector3d& a1, double w, const Vector3d& target, double mu, Derivatives<6>* d) {
  const Vector3d delta = (1.0 - w) * a0 + w * a1 - target;
  const double value = 0.5 * mu * delta.squaredNorm();
  if (!d) return value;
  d->gradient << mu * (1.0 - w) * delta, mu * w * delta;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  d->hessian.block<3, 3>(0, 0) = mu * (1.0 - w) * (1.0 - w) * I;
  d->hessian.block<3, 3>(0, 3) = mu * w * (1.0 - w) * I;
  d->hessian.block<3, 3>(3, 0) = mu * w * (1.0 - w) * I;
  d->hessian.block<3, 3>(3, 3) = mu * w * w * I;
  return value;
}

double scaleTarget(double s, double target, double mu, Derivatives<1>* d) {
  const double value = 0.5 * mu * (s - target) * (s - target);
  if (d) {
    d->gradient(0) = mu * (s - target);
    d->hessian(0, 0) = mu;
  }
  return value;
}

}  // namespace cw::core::energy
