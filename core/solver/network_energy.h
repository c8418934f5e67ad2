#pragma once
#include "core/solver/assembly.h"
#include "core/solver/collision.h"
#include "core/solver/network.h"

#include <limits>
#include <functional>
#include <vector>

namespace cw::core {

class WorkPool;

/** A configuration of a network: every curve vertex's surface point (curves one after the
 *  other), each curve's scale, and two curve parameters per connection (tA, tB). */
struct NetworkState {
  std::vector<SurfacePoint> points;
  std::vector<double> scales;
  std::vector<double> t;
  /** Per connection side, the edge whose direction is the tangent of eq. 7, or -1 for the
   *  edge holding t. The solver fixes it at the start of a step: with a sliding parameter the
   *  containing edge, and with it the tangent, jumps where t crosses a vertex, and a line
   *  search needs an energy without jumps. */
  std::vector<int> tangentEdge;
};

/** The energy of a state, term by term, and the smallest distance between edges of different
 *  curves among the pairs closer than d_max (+inf when there is none). */
struct EnergyBreakdown {
  double bending = 0, stretching = 0, barrier = 0, contact = 0, tangent = 0, pull = 0, scale = 0;
  double minDistance = std::numeric_limits<double>::infinity();
  double total() const { return bending + stretching + barrier + contact + tangent + pull + scale; }
};

/** The total energy of section 3 over a network, its degrees of freedom and the topology the
 *  collision code needs. Curves outside the active set (and locked curves) are fixed obstacles
 *  and anchors: they carry no DOFs, and terms that involve no DOF at all are left out (they are
 *  constant). Scalar indices: curve c's scale is c, connection k's tA and tB are
 *  curveCount + 2k and curveCount + 2k + 1. */
class NetworkEnergy {
public:
  /** activeCurves: the curves that may move (locked ones are dropped). Throws InputError for
   *  an index that is not a curve. */
  NetworkEnergy(const Network& network, const std::vector<int>& activeCurves);

  const DofLayout& layout() const { return layout_; }
  const EdgeSet& edges() const { return edges_; }
  int vertexCount() const { return vertexBase_.back(); }
  int vertexBase(int curve) const { return vertexBase_[curve]; }
  int edgeBase(int curve) const { return edgeBase_[curve]; }
  bool curveActive(int curve) const { return edges_.moving[curve] != 0; }
  int scaleScalar(int curve) const { return curve; }
  int tScalar(int connection, int side) const { return curveCount_ + 2 * connection + side; }

  /** The state stored in the network (connection parameters from the connections). */
  NetworkState stateOf(const Network& network) const;
  /** Writes a state back (curve points, scales, sliding connection parameters). */
  void storeState(const NetworkState& state, Network& network) const;

  /** Edge pairs exempt from the barrier near each connection (see NetworkParameters), plus
   *  those of `previous` still closer than d_max: a pair leaves the exempt set only where its
   *  barrier is zero, so sliding connections and changing scales never make the energy jump. */
  PairExemptions exemptions(const Network& network, const NetworkState& state,
                            const std::vector<Eigen::Vector3d>& positions, const PairExemptions& previous) const;

  /** The energy at `state` with vertex frames `frames` (one per vertex, from the surface) and
   *  the candidate barrier pairs `pairs` (pairs beyond d_max contribute nothing). With an
   *  assembler, also its gradient and Hessian in the DOFs (the assembler must have begun).
   *  With a pool, each curve's own terms (bending, stretching, scale) are evaluated in
   *  parallel, in chunks of whole curves fixed by the network, so the result is the same.
   *  `terms` selects a part; the parts fill different buckets of the breakdown, so their sum
   *  is the whole. */
  enum class Terms {
    All,
    Curves,    ///< each curve's own: bending, stretching, scale
    Coupling,  ///< pulls, connections, barrier pairs: the only ones that bring new Hessian entries
  };
  EnergyBreakdown evaluate(const Network& network, const NetworkState& state, const std::vector<VertexFrame>& frames,
                           const std::vector<EdgePair>& pairs, HessianAssembler* assembler, WorkPool* pool = nullptr,
                           Terms terms = Terms::All) const;
  /** Calls visit(slots, n, shallow) for every coupling term that evaluate() would add to an
   *  assembler at `state` (positions x): pulls, connections (their tangent terms on the edges
   *  the next step fixes) and the pairs closer than d_max, so that the pattern of the next
   *  Hessian can be reserved and analysed before it is assembled. `shallow`: a pair whose gap
   *  is over kShallowPairGap (see there). */
  void couplingPattern(const Network& network, const NetworkState& state, const std::vector<Eigen::Vector3d>& x,
                       const std::vector<EdgePair>& pairs,
                       const std::function<void(const Slot*, int, bool shallow)>& visit) const;
  /** A pair of edges at distance d is shallow when (d - d_min) > kShallowPairGap (d_max - d_min):
   *  the barrier's second derivative there is under a quarter of mu / (d_max - d_min)^2, against
   *  99 of those a tenth of the way from d_min (the barrier and its derivatives vanish at d_max).
   *  Where the Hessian's pattern does not hold a shallow pair's entries, evaluate() adds its
   *  energy and gradient and leaves its Hessian out; so pairs coming within d_max do not change
   *  the pattern, and make the solver analyse it again, on nearly every step (402 of 500 steps
   *  at 83 circles; docs/benchmarks.md, "Shallow pairs"). Keeping the Hessian's blocks within
   *  each curve instead (those the pattern holds) slowed the packings down. */
  static constexpr double kShallowPairGap = 0.9;
  /** Whether a pair at squared distance h is shallow (see kShallowPairGap). */
  static bool shallowPair(double h, double dMin, double dMax) {
    const double d = dMin + kShallowPairGap * (dMax - dMin);
    return h > d * d;
  }
  /** Chunks of curves evaluate() splits the curves' own terms into. */
  int chunkCount() const { return static_cast<int>(chunkStart_.size()) - 1; }

private:
  // Every curve's own terms, in parallel chunks; false at an infinite one.
  bool curvesTerms(const Network& network, const NetworkState& state, const std::vector<VertexFrame>& frames,
                   HessianAssembler* assembler, WorkPool* pool, EnergyBreakdown& out) const;
  // The own terms of curves [c0, c1) into `out` on assembler lane `lane`; false at an infinite one.
  bool curveTerms(const Network& network, const NetworkState& state, const std::vector<VertexFrame>& frames, int c0,
                  int c1, HessianAssembler* assembler, int lane, EnergyBreakdown& out) const;
  // The barrier of every pair closer than d_max into `out` (infinite at one within d_min).
  void barrierTerms(const Network& network, const std::vector<VertexFrame>& frames, const std::vector<EdgePair>& pairs,
                    HessianAssembler* assembler, EnergyBreakdown& out) const;

  int curveCount_ = 0;
  std::vector<int> chunkStart_;  // first curve of each chunk, and curveCount_
  std::vector<int> vertexBase_, edgeBase_;
  EdgeSet edges_;
  DofLayout layout_;
};

}  // namespace cw::core
