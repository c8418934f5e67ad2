#include "core/solver/collision.h"

#include "core/solver/energies/segment_distance.h"

#include <CGAL/box_intersection_d.h>
#include <algorithm>
#include <array>
#include <cmath>

namespace cw::core {
namespace {

// The box type CGAL's box_intersection_d reads: coordinates and an id (the edge index).
struct EdgeBox {
  using NT = double;
  using ID = std::size_t;
  double lo[3], hi[3];
  int edge;
  static int dimension() { return 3; }
  double min_coord(int d) const { return lo[d]; }
  double max_coord(int d) const { return hi[d]; }
  std::size_t id() const { return static_cast<std::size_t>(edge); }
};

std::uint64_t key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

void PairExemptions::add(int a, int b) { pairs_.push_back(key(a, b)); }

void PairExemptions::finish() {
  std::sort(pairs_.begin(), pairs_.end());
  pairs_.erase(std::unique(pairs_.begin(), pairs_.end()), pairs_.end());
}

std::vector<EdgePair> PairExemptions::pairs() const {
  std::vector<EdgePair> out;
  for (std::uint64_t k : pairs_) out.push_back({int(k >> 32), int(k & 0xffffffffu)});
  return out;
}

bool PairExemptions::contains(int a, int b) const {
  return !pairs_.empty() && std::binary_search(pairs_.begin(), pairs_.end(), key(a, b));
}

std::vector<EdgePair> findEdgePairs(const EdgeSet& edges, std::span<const Eigen::Vector3d> x0,
                                    std::span<const Eigen::Vector3d> x1, double margin,
                                    std::span<const double> edgeMargin, const PairExemptions& exempt) {
  const int n = static_cast<int>(edges.vertices.size());
  std::vector<EdgeBox> boxes;
  boxes.reserve(n);
  for (int e = 0; e < n; ++e) {
    const auto [i, j] = edges.vertices[e];
    EdgeBox b;
    const double m = margin + (edgeMargin.empty() ? 0.0 : edgeMargin[e]);
    for (int d = 0; d < 3; ++d) {
      const double c[4] = {x0[i](d), x0[j](d), x1[i](d), x1[j](d)};
      b.lo[d] = std::min({c[0], c[1], c[2], c[3]}) - m;
      b.hi[d] = std::max({c[0], c[1], c[2], c[3]}) + m;
    }
    b.edge = e;
    boxes.push_back(b);
  }
  std::vector<EdgePair> pairs;
  auto report = [&](const EdgeBox& a, const EdgeBox& b) {
    const int ca = edges.curve[a.edge], cb = edges.curve[b.edge];
    if (ca == cb || (!edges.moving[ca] && !edges.moving[cb])) return;
    if (exempt.contains(a.edge, b.edge)) return;
    pairs.push_back({std::min(a.edge, b.edge), std::max(a.edge, b.edge)});
  };
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(boxes.begin(), boxes.end(), report);
  std::sort(pairs.begin(), pairs.end(), [](const EdgePair& l, const EdgePair& r) {
    return l.a != r.a ? l.a < r.a : l.b < r.b;
  });
  return pairs;
}

double timeOfImpact(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                    const Eigen::Vector3d& q1, const Eigen::Vector3d& p0e, const Eigen::Vector3d& p1e,
                    const Eigen::Vector3d& q0e, const Eigen::Vector3d& q1e, double threshold) {
  const Eigen::Vector3d dp0 = p0e - p0, dp1 = p1e - p1, dq0 = q0e - q0, dq1 = q1e - q1;
  // Any point of a linearly moving segment moves by a convex combination of its end motions.
  const double speed = std::max(dp0.norm(), dp1.norm()) + std::max(dq0.norm(), dq1.norm());
  auto distance = [&](double t) {
    return std::sqrt(energy::segmentDistanceSquared(p0 + t * dp0, p1 + t * dp1, q0 + t * dq0, q1 + t * dq1, nullptr));
  };
  double t = 0.0;
  double gap = distance(0.0) - threshold;
  if (gap <= 0) return 0.0;
  if (speed <= 0) return 1.0;
  const double gap0 = gap;
  for (int it = 0; it < 200; ++it) {
    const double dt = gap / speed;
    if (t + dt >= 1.0) {
      // One more check: the far end may still be clear of the threshold.
      return 1.0;
    }
    t += dt;
    gap = distance(t) - threshold;
    // Stop once the gap has nearly closed: t is then a safe (slightly early) contact time.
    if (gap < 1e-3 * gap0) return t;
  }
  return t;
}

}  // namespace cw::core
