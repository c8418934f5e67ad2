#pragma once
// Helpers shared by the sketch tests.
#include "core/util/input_error.h"

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace cw::test {

/** The InputError message `f` throws, or "no error". */
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

/** Distance from p to an open polyline. */
inline double distanceToPolyline(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
    const Eigen::Vector3d d = poly[i + 1] - poly[i];
    const double f = std::clamp((p - poly[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (poly[i] + f * d - p).norm());
  }
  return best;
}

}  // namespace cw::test
