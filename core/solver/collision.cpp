#include "core/solver/collision.h"

#include "core/solver/energies/segment_distance.h"
#include "core/solver/work_pool.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace cw::core {
namespace {

constexpr int kChunks = 4;  // of the broad phase's parallel loops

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
                                    std::span<const double> edgeMargin, const PairExemptions& exempt,
                                    WorkPool* pool) {
  const int n = static_cast<int>(edges.vertices.size());
  std::vector<EdgePair> pairs;
  if (n == 0) return pairs;
  auto parallel = [&](int count, const auto& task) {
    if (pool) pool->run(count, task);
    else for (int k = 0; k < count; ++k) task(k);
  };
  // Chunks of the work: edges for the boxes, cells for the pairs (the same on any threads).
  const int chunks = std::clamp(n / 512, 1, kChunks);
  std::vector<Eigen::Vector3d> lo(n), hi(n);
  std::vector<double> extent(n);
  std::array<Eigen::Vector3d, kChunks> chunkLo, chunkHi;
  parallel(chunks, [&](int k) {
    Eigen::Vector3d l = Eigen::Vector3d::Constant(1e300), h = Eigen::Vector3d::Constant(-1e300);
    for (int e = int(long(n) * k / chunks); e < int(long(n) * (k + 1) / chunks); ++e) {
      const auto [i, j] = edges.vertices[e];
      const double m = margin + (edgeMargin.empty() ? 0.0 : edgeMargin[e]);
      lo[e] = x0[i].cwiseMin(x0[j]).cwiseMin(x1[i]).cwiseMin(x1[j]).array() - m;
      hi[e] = x0[i].cwiseMax(x0[j]).cwiseMax(x1[i]).cwiseMax(x1[j]).array() + m;
      extent[e] = (hi[e] - lo[e]).maxCoeff();
      l = l.cwiseMin(lo[e]);
      h = h.cwiseMax(hi[e]);
    }
    chunkLo[k] = l, chunkHi[k] = h;
  });
  Eigen::Vector3d all0 = chunkLo[0], all1 = chunkHi[0];
  for (int k = 1; k < chunks; ++k) all0 = all0.cwiseMin(chunkLo[k]), all1 = all1.cwiseMax(chunkHi[k]);
  auto overlap = [&](int a, int b) {
    return !((lo[a].array() > hi[b].array()).any() || (lo[b].array() > hi[a].array()).any());
  };
  auto report = [&](int a, int b, std::vector<EdgePair>& out) {
    const int ca = edges.curve[a], cb = edges.curve[b];
    if (ca == cb || (!edges.moving[ca] && !edges.moving[cb])) return;
    if (!overlap(a, b)) return;
    if (exempt.contains(a, b)) return;
    out.push_back({std::min(a, b), std::max(a, b)});
  };

  // Uniform grid with cells the size of a typical box; boxes spanning more than 4 cells in some
  // direction (rare: big moves) are tested against every box instead.
  std::vector<double> sorted = extent;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  double h = std::max(sorted[n / 2], 1e-12 * (all1 - all0).norm());
  Eigen::Array3i dims;
  for (;;) {
    dims = ((all1 - all0).array() / h).floor().cast<int>() + 1;
    if (double(dims.x()) * dims.y() * dims.z() <= 8.0 * n + 64) break;
    h *= 1.5;
  }
  auto cellOf = [&](const Eigen::Vector3d& p) {
    return ((p - all0).array() / h).floor().cast<int>().min(dims - 1).max(0).eval();
  };
  // Each box's cells, once (cellOf is monotone in each coordinate, so the cell of the low corner
  // of two boxes' overlap is the larger of their low cells).
  std::vector<Eigen::Array3i> cell0(n), cell1(n);
  parallel(chunks, [&](int k) {
    for (int e = int(long(n) * k / chunks); e < int(long(n) * (k + 1) / chunks); ++e)
      cell0[e] = cellOf(lo[e]), cell1[e] = cellOf(hi[e]);
  });
  std::vector<int> big, small;
  for (int e = 0; e < n; ++e) ((cell1[e] - cell0[e]).maxCoeff() >= 4 ? big : small).push_back(e);
  const long cells = long(dims.x()) * dims.y() * dims.z();
  auto index = [&](int x, int y, int z) { return (long(z) * dims.y() + y) * dims.x() + x; };
  // Boxes sorted by cell (counting sort).
  std::vector<int> start(cells + 1, 0);
  auto forCells = [&](int e, const auto& visit) {
    const Eigen::Array3i &c0 = cell0[e], &c1 = cell1[e];
    for (int z = c0.z(); z <= c1.z(); ++z)
      for (int y = c0.y(); y <= c1.y(); ++y)
        for (int x = c0.x(); x <= c1.x(); ++x) visit(index(x, y, z));
  };
  for (int e : small) forCells(e, [&](long c) { ++start[c + 1]; });
  for (long c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<int> fill(start.begin(), start.end() - 1), entries(start[cells]);
  for (int e : small) forCells(e, [&](long c) { entries[fill[c]++] = e; });
  // Pairs in each cell, reported once: in the cell holding the low corner of the boxes' overlap.
  std::array<std::vector<EdgePair>, kChunks> found;
  parallel(chunks, [&](int k) {
    for (long c = cells * k / chunks; c < cells * (k + 1) / chunks; ++c)
      for (int i = start[c]; i < start[c + 1]; ++i)
        for (int j = i + 1; j < start[c + 1]; ++j) {
          const int a = entries[i], b = entries[j];
          if (edges.curve[a] == edges.curve[b] || !overlap(a, b)) continue;
          const Eigen::Array3i owner = cell0[a].max(cell0[b]);
          if (index(owner.x(), owner.y(), owner.z()) != c) continue;
          report(a, b, found[k]);
        }
  });
  for (int k = 0; k < chunks; ++k) pairs.insert(pairs.end(), found[k].begin(), found[k].end());
  for (std::size_t i = 0; i < big.size(); ++i) {
    for (int e : small) report(big[i], e, pairs);
    for (std::size_t j = i + 1; j < big.size(); ++j) report(big[i], big[j], pairs);
  }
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
