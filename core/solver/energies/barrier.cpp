#include "core/solver/energies/energies.h"
#include "core/solver/energies/segment_distance.h"

#include <cmath>
#include <limits>

namespace cw::core::energy {

BarrierValue barrierOfDistance(double dist, double dMin, double dMax, double mu) {
  BarrierValue b;
  if (dist >= dMax) return b;
  if (!(dist > dMin)) {
    b.value = std::numeric_limits<double>::infinity();
    return b;
  }
  const double k = 1.0 / (dMax - dMin);
  const double x = (dist - dMin) * k;
  b.value = mu * (-std::log(x) - 0.5 * x * x + 2.0 * x - 1.5);
  b.first = mu * (-1.0 / x - x + 2.0) * k;
  b.second = mu * (1.0 / (x * x) - 1.0) * k * k;
  return b;
}

double barrier(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0, const Vector3d& q1, double dMin,
               double dMax, double mu, Derivatives<12>* d) {
  const double h = segmentDistanceSquared(p0, p1, q0, q1, nullptr);
  if (h >= dMax * dMax) {
    if (d) {
      d->gradient.setZero();
      d->hessian.setZero();
    }
    return 0.0;
  }
  const double dist = std::sqrt(h);
  const BarrierValue b = barrierOfDistance(dist, dMin, dMax, mu);
  if (!d || !std::isfinite(b.value)) return b.value;
  Derivatives<12> dh;
  segmentDistanceSquared(p0, p1, q0, q1, &dh);
  // d = sqrt(h): grad d = grad h / (2 d), H_d = H_h / (2 d) - grad h grad h^T / (4 d^3).
  const Eigen::Matrix<double, 12, 1> gd = dh.gradient / (2.0 * dist);
  d->gradient = b.first * gd;
  d->hessian = b.second * gd * gd.transpose() +
               b.first * (dh.hessian / (2.0 * dist) - dh.gradient * dh.gradient.transpose() / (4.0 * dist * dist * dist));
  return b.value;
}

}  // namespace cw::core::energy
