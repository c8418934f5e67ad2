#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace cw::core {

class WorkPool;

/** Two edges of different curves, as global edge indices (a < b). */
struct EdgePair {
  int a = 0, b = 0;
  bool operator==(const EdgePair&) const = default;
};

/** The edges of a set of curves, as the collision code sees them: global vertex indices per
 *  edge, the curve of each edge, and whether the curve moves (inactive curves are obstacles). */
struct EdgeSet {
  std::vector<std::array<int, 2>> vertices;
  std::vector<int> curve;
  std::vector<char> moving;  ///< per curve
};

/** Pairs exempt from the barrier and the crossing check (edges at a connection), sorted. */
class PairExemptions {
public:
  void clear() { pairs_.clear(); }
  void add(int a, int b);
  void finish();
  bool contains(int a, int b) const;
  bool empty() const { return pairs_.empty(); }
  /** The pairs, decoded. */
  std::vector<EdgePair> pairs() const;

private:
  std::vector<std::uint64_t> pairs_;
};

/** Broad phase (a uniform grid over the boxes, counting-sorted): pairs of edges of different curves, at least one of
 *  them moving, whose bounding boxes over both configurations x0 and x1 (x1 may equal x0),
 *  each grown by `margin` plus the edge's own `edgeMargin` (optional), overlap. Exempt pairs
 *  are left out. The boxes of two segments at distance d overlap whenever the two margins sum
 *  to at least d. With a pool, the boxes and the cells' pairs are found in parallel (the
 *  result, sorted, is the same). */
std::vector<EdgePair> findEdgePairs(const EdgeSet& edges, std::span<const Eigen::Vector3d> x0,
                                    std::span<const Eigen::Vector3d> x1, double margin,
                                    std::span<const double> edgeMargin, const PairExemptions& exempt,
                                    WorkPool* pool = nullptr);

/** Conservative advancement along the linear motion of two segments from (p0, p1, q0, q1) to
 *  (p0', p1', q0', q1'): the largest tau in [0, 1] such that the segment distance stays above
 *  `threshold` on [0, tau] (returns 1 if it never reaches it). Each advance moves by
 *  (d - threshold) / (relative speed bound), so it never passes the threshold. */
double timeOfImpact(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                    const Eigen::Vector3d& q1, const Eigen::Vector3d& p0e, const Eigen::Vector3d& p1e,
                    const Eigen::Vector3d& q0e, const Eigen::Vector3d& q1e, double threshold);

}  // namespace cw::core
