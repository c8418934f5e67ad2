#include "core/solver/network_energy.h"

#include "core/solver/energies/segment_distance.h"
#include "core/solver/work_pool.h"
#include "core/util/input_error.h"

#include <array>
#include <cmath>

namespace cw::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Chunks of the curves' own terms: up to kMaxChunks (more than two threads need, so that a
// late thread leaves less to wait for), of at least kChunkVertices free vertices each.
constexpr int kMaxChunks = 4;
constexpr int kChunkVertices = 100;

// Rest arc-length distance from t to edge e's interval, wrapping on closed curves.
double arcDistanceToEdge(const RestShape& rest, int e, double t) {
  const double a = rest.arcLength[e], b = a + rest.edgeLengths[e];
  auto dist = [&](double x) { return std::max({0.0, a - x, x - b}); };
  double d = dist(t);
  if (rest.closed) d = std::min({d, dist(t - rest.length), dist(t + rest.length)});
  return d;
}

}  // namespace

NetworkEnergy::NetworkEnergy(const Network& network, const std::vector<int>& activeCurves)
    : curveCount_(network.curveCount()) {
  edges_.moving.assign(curveCount_, 0);
  for (int c : activeCurves) {
    if (c < 0 || c >= curveCount_) throw InputError("active set: no curve " + std::to_string(c));
    if (!network.isLocked(c)) edges_.moving[c] = 1;
  }
  vertexBase_.assign(curveCount_ + 1, 0);
  edgeBase_.assign(curveCount_ + 1, 0);
  for (int c = 0; c < curveCount_; ++c) {
    const RestShape& rest = network.curves()[c].rest;
    vertexBase_[c + 1] = vertexBase_[c] + rest.vertexCount();
    edgeBase_[c + 1] = edgeBase_[c] + rest.edgeCount();
    for (int e = 0; e < rest.edgeCount(); ++e) {
      edges_.vertices.push_back({vertexBase_[c] + rest.edgeStart(e), vertexBase_[c] + rest.edgeEnd(e)});
      edges_.curve.push_back(c);
    }
  }
  // DOFs curve by curve: (u, v) of each free vertex, then the scale.
  layout_.vertexDof.assign(vertexBase_.back(), -1);
  layout_.scalarDof.assign(curveCount_ + 2 * network.connections().size(), -1);
  int dof = 0;
  for (int c = 0; c < curveCount_; ++c) {
    if (!edges_.moving[c]) continue;
    for (int i = 0; i < network.curves()[c].rest.vertexCount(); ++i)
      if (!network.isPinned(c, i)) {
        layout_.vertexDof[vertexBase_[c] + i] = dof;
        dof += 2;
      }
    layout_.scalarDof[scaleScalar(c)] = dof++;
  }
  for (std::size_t k = 0; k < network.connections().size(); ++k) {
    const Connection& cn = network.connections()[k];
    if (cn.slideA && edges_.moving[cn.curveA]) layout_.scalarDof[tScalar(int(k), 0)] = dof++;
    if (cn.slideB && edges_.moving[cn.curveB]) layout_.scalarDof[tScalar(int(k), 1)] = dof++;
  }
  layout_.dofCount = dof;
  // Chunks of about equal numbers of free vertices.
  std::vector<int> weight(curveCount_);
  long total = 0;
  for (int c = 0; c < curveCount_; ++c) {
    for (int v = vertexBase_[c]; v < vertexBase_[c + 1]; ++v) weight[c] += layout_.vertexDof[v] >= 0;
    total += weight[c];
  }
  const int chunks = static_cast<int>(std::clamp<long>(total / kChunkVertices, 1, kMaxChunks));
  chunkStart_.assign(1, 0);
  long sum = 0;
  for (int c = 0; c < curveCount_; ++c) {
    sum += weight[c];
    if (static_cast<int>(chunkStart_.size()) < chunks && sum * chunks >= total * static_cast<long>(chunkStart_.size()))
      chunkStart_.push_back(c + 1);
  }
  chunkStart_.push_back(curveCount_);
  if (chunkStart_.size() > 2 && chunkStart_[chunkStart_.size() - 2] == curveCount_) chunkStart_.pop_back();
}

NetworkState NetworkEnergy::stateOf(const Network& network) const {
  NetworkState s;
  for (const EmbeddedCurve& c : network.curves()) {
    s.points.insert(s.points.end(), c.points.begin(), c.points.end());
    s.scales.push_back(c.scale);
  }
  for (const Connection& c : network.connections()) {
    s.t.push_back(c.tA);
    s.t.push_back(c.tB);
  }
  s.tangentEdge.assign(s.t.size(), -1);
  return s;
}

void NetworkEnergy::storeState(const NetworkState& state, Network& network) const {
  for (int c = 0; c < curveCount_; ++c) {
    if (!edges_.moving[c]) continue;
    std::vector<SurfacePoint> pts(state.points.begin() + vertexBase_[c], state.points.begin() + vertexBase_[c + 1]);
    network.setCurveState(c, pts, state.scales[c]);
  }
  for (std::size_t k = 0; k < network.connections().size(); ++k) {
    Connection cn = network.connections()[k];
    cn.tA = state.t[2 * k];
    cn.tB = state.t[2 * k + 1];
    if (!(cn == network.connections()[k])) network.setConnection(int(k), cn);
  }
}

PairExemptions NetworkEnergy::exemptions(const Network& network, const NetworkState& state,
                                         const std::vector<Eigen::Vector3d>& positions,
                                         const PairExemptions& previous) const {
  PairExemptions ex;
  const double dMax = network.parameters().dMax;
  for (const EdgePair& p : previous.pairs()) {
    const auto [p0, p1] = edges_.vertices[p.a];
    const auto [q0, q1] = edges_.vertices[p.b];
    if (energy::segmentDistanceSquared(positions[p0], positions[p1], positions[q0], positions[q1], nullptr) < dMax * dMax)
      ex.add(p.a, p.b);
  }
  const double clearance = network.parameters().connectionClearance;
  for (std::size_t k = 0; k < network.connections().size(); ++k) {
    const Connection& cn = network.connections()[k];
    auto near = [&](int curve, double t) {
      std::vector<int> out;
      const RestShape& rest = network.curves()[curve].rest;
      const double reach = clearance / state.scales[curve];  // clearance in rest arc length
      for (int e = 0; e < rest.edgeCount(); ++e)
        if (arcDistanceToEdge(rest, e, t) <= reach) out.push_back(edgeBase_[curve] + e);
      return out;
    };
    const std::vector<int> a = near(cn.curveA, state.t[2 * k]), b = near(cn.curveB, state.t[2 * k + 1]);
    for (int i : a)
      for (int j : b) ex.add(i, j);
  }
  ex.finish();
  return ex;
}

bool NetworkEnergy::curveTerms(const Network& network, const NetworkState& state,
                              const std::vector<VertexFrame>& frames, int c0, int c1, HessianAssembler* assembler,
                              int lane, EnergyBreakdown& out) const {
  const Stiffness& mu = network.parameters().stiffness;
  auto x = [&](int v) -> const Eigen::Vector3d& { return frames[v].x; };
  auto free = [&](int v) { return layout_.vertexDof[v] >= 0; };
  const auto S = SlotKind::Scalar;
  if (assembler) assembler->beginFixedBlock(lane);
  for (int c = c0; c < c1; ++c) {
    const EmbeddedCurve& curve = network.curves()[c];
    const RestShape& rest = curve.rest;
    const int base = vertexBase_[c], n = rest.vertexCount();
    const double s = state.scales[c];
    const bool scaleFree = layout_.scalarDof[scaleScalar(c)] >= 0;
    if (mu.bending > 0)
      for (int i = rest.closed ? 0 : 1; i < (rest.closed ? n : n - 1); ++i) {
        const int a = base + (i + n - 1) % n, m = base + i, b = base + (i + 1) % n;
        if (!free(a) && !free(m) && !free(b)) continue;
        energy::Derivatives<9> d;
        const double v = energy::bendingInEdges(x(a), x(m), x(b), frames[m].n, rest.curvatures[i],
                                                rest.voronoiLength(i), mu.bending, assembler ? &d : nullptr);
        if (!std::isfinite(v)) {
          out.bending = kInf;
          if (assembler) assembler->endFixedBlock(lane);  // back to searching (the rest is not added)
          return false;
        }
        out.bending += v;
        if (assembler) assembler->addBending(a, m, b, d, lane);
      }
    if (mu.stretching > 0)
      for (int e = 0; e < rest.edgeCount(); ++e) {
        const int a = base + rest.edgeStart(e), b = base + rest.edgeEnd(e);
        if (!free(a) && !free(b) && !scaleFree) continue;
        energy::StretchingParts d;
        if (!energy::stretchingParts(x(a), x(b), s, rest.edgeLengths[e], mu.stretching, d)) {
          out.stretching = kInf;
          if (assembler) assembler->endFixedBlock(lane);
          return false;
        }
        out.stretching += d.value;
        if (assembler) assembler->addStretching(a, b, scaleScalar(c), d, lane);
      }
    if (curve.targetScale && mu.scale > 0 && scaleFree) {
      const Slot slots[1] = {{S, scaleScalar(c)}};
      energy::Derivatives<1> d;
      const double v = energy::scaleTarget(s, *curve.targetScale, mu.scale, assembler ? &d : nullptr);
      if (!std::isfinite(v)) {
        out.scale = kInf;
      } else {
        out.scale += v;
        if (assembler) assembler->add(slots, 1, d, false, lane);
      }
    }
  }
  if (assembler) assembler->endFixedBlock(lane);
  return true;
}

bool NetworkEnergy::curvesTerms(const Network& network, const NetworkState& state,
                               const std::vector<VertexFrame>& frames, HessianAssembler* assembler, WorkPool* pool,
                               EnergyBreakdown& out) const {
  // Each curve's own terms touch only its own DOFs: chunks of curves run on their own
  // assembler lanes, in parallel with a pool, and their sums are added in chunk order.
  const int chunks = chunkCount();
  std::array<EnergyBreakdown, kMaxChunks> part;
  std::array<char, kMaxChunks> complete{};
  if (assembler) assembler->setLanes(chunks);
  auto chunk = [&](int k) {
    complete[k] = curveTerms(network, state, frames, chunkStart_[k], chunkStart_[k + 1], assembler, k, part[k]);
  };
  if (pool) {
    pool->run(chunks, chunk);
  } else {
    for (int k = 0; k < chunks; ++k) chunk(k);
  }
  bool finite = true;
  for (int k = 0; k < chunks; ++k) {
    out.bending += part[k].bending;
    out.stretching += part[k].stretching;
    out.scale += part[k].scale;
    finite = finite && complete[k];
  }
  return finite;
}

EnergyBreakdown NetworkEnergy::evaluate(const Network& network, const NetworkState& state,
                                        const std::vector<VertexFrame>& frames, const std::vector<EdgePair>& pairs,
                                        HessianAssembler* assembler, WorkPool* pool, Terms terms) const {
  const NetworkParameters& P = network.parameters();
  const Stiffness& mu = P.stiffness;
  auto anyFree = [&](const Slot* s, int n) {
    for (int i = 0; i < n; ++i)
      if (layout_.isFree(s[i])) return true;
    return false;
  };
  auto x = [&](int v) -> const Eigen::Vector3d& { return frames[v].x; };

  EnergyBreakdown out;
  if (terms != Terms::Coupling) {
    const bool finite = curvesTerms(network, state, frames, assembler, pool, out);
    if (!finite || terms == Terms::Curves) return out;  // infinite: the state is rejected as a whole
  }

  // Adds one term; false when it is infinite.
  auto term = [&](double& bucket, double value, const Slot* slots, int n, const auto& d, bool spring = false) {
    if (!std::isfinite(value)) {
      bucket = kInf;
      return false;
    }
    bucket += value;
    if (assembler) assembler->add(slots, n, d, spring);
    return true;
  };
  const auto X = SlotKind::Position, S = SlotKind::Scalar;

  if (mu.pull > 0)
    for (const Pull& p : network.pulls()) {
      const RestShape& rest = network.curves()[p.curve].rest;
      const CurveLocation loc = locateOnCurve(rest, p.t);
      const int a = vertexBase_[p.curve] + rest.edgeStart(loc.edge), b = vertexBase_[p.curve] + rest.edgeEnd(loc.edge);
      const Slot slots[2] = {{X, a}, {X, b}};
      if (!anyFree(slots, 2)) continue;
      energy::Derivatives<6> d;
      const double v = energy::pull(x(a), x(b), loc.weight, p.target, mu.pull, assembler ? &d : nullptr);
      term(out.pull, v, slots, 2, d, true);
    }

  for (std::size_t k = 0; k < network.connections().size(); ++k) {
    const Connection& cn = network.connections()[k];
    const RestShape& ra = network.curves()[cn.curveA].rest;
    const RestShape& rb = network.curves()[cn.curveB].rest;
    const CurveLocation la = locateOnCurve(ra, state.t[2 * k]), lb = locateOnCurve(rb, state.t[2 * k + 1]);
    const int a0 = vertexBase_[cn.curveA] + ra.edgeStart(la.edge), a1 = vertexBase_[cn.curveA] + ra.edgeEnd(la.edge);
    const int b0 = vertexBase_[cn.curveB] + rb.edgeStart(lb.edge), b1 = vertexBase_[cn.curveB] + rb.edgeEnd(lb.edge);
    if (mu.contact > 0) {
      const Slot slots[6] = {{X, a0}, {X, a1}, {X, b0}, {X, b1}, {S, tScalar(int(k), 0)}, {S, tScalar(int(k), 1)}};
      if (anyFree(slots, 6)) {
        energy::Derivatives<14> d;
        const double v = energy::contact(x(a0), x(a1), la.weight, ra.edgeLengths[la.edge], x(b0), x(b1), lb.weight,
                                         rb.edgeLengths[lb.edge], mu.contact, assembler ? &d : nullptr,
                                         assembler && springsGaussNewton(assembler->model()));
        term(out.contact, v, slots, 6, d, true);
      }
    }
    if (cn.angle && mu.tangent > 0) {
      const int ea = state.tangentEdge[2 * k] >= 0 ? state.tangentEdge[2 * k] : la.edge;
      const int eb = state.tangentEdge[2 * k + 1] >= 0 ? state.tangentEdge[2 * k + 1] : lb.edge;
      const int ta0 = vertexBase_[cn.curveA] + ra.edgeStart(ea), ta1 = vertexBase_[cn.curveA] + ra.edgeEnd(ea);
      const int tb0 = vertexBase_[cn.curveB] + rb.edgeStart(eb), tb1 = vertexBase_[cn.curveB] + rb.edgeEnd(eb);
      const Slot slots[4] = {{X, ta0}, {X, ta1}, {X, tb0}, {X, tb1}};
      if (anyFree(slots, 4)) {
        energy::Derivatives<12> d;
        const double v = energy::tangentAngle(x(ta0), x(ta1), x(tb0), x(tb1), *cn.angle, mu.tangent, assembler ? &d : nullptr);
        if (!term(out.tangent, v, slots, 4, d)) return out;
      }
    }
  }

  barrierTerms(network, frames, pairs, assembler, out);
  return out;
}

void NetworkEnergy::barrierTerms(const Network& network, const std::vector<VertexFrame>& frames,
                                 const std::vector<EdgePair>& pairs, HessianAssembler* assembler,
                                 EnergyBreakdown& out) const {
  const NetworkParameters& P = network.parameters();
  const double mu = P.stiffness.intersection;
  const auto X = SlotKind::Position;
  auto x = [&](int v) -> const Eigen::Vector3d& { return frames[v].x; };
  const double dMin = P.dMin(), dMax = P.dMax;
  for (const EdgePair& pr : pairs) {
    const auto [p0, p1] = edges_.vertices[pr.a];
    const auto [q0, q1] = edges_.vertices[pr.b];
    const double h = energy::segmentDistanceSquared(x(p0), x(p1), x(q0), x(q1), nullptr);
    if (h >= dMax * dMax) continue;
    out.minDistance = std::min(out.minDistance, std::sqrt(h));
    const Slot slots[4] = {{X, p0}, {X, p1}, {X, q0}, {X, q1}};
    if (mu <= 0 && h > dMin * dMin) continue;
    energy::Derivatives<12> d;
    const double v = h <= dMin * dMin ? kInf
                                      : energy::barrier(x(p0), x(p1), x(q0), x(q1), dMin, dMax, mu,
                                                        assembler ? &d : nullptr);
    if (!std::isfinite(v)) {
      out.barrier = kInf;
      return;
    }
    out.barrier += v;
    if (!assembler) continue;
    if (shallowPair(h, dMin, dMax) && !assembler->covers(slots, 4))
      assembler->addGradientOnly(slots, 4, d.gradient.data());
    else
      assembler->add(slots, 4, d);
  }
}

void NetworkEnergy::couplingPattern(const Network& network, const NetworkState& state,
                                    const std::vector<Eigen::Vector3d>& x, const std::vector<EdgePair>& pairs,
                                    const std::function<void(const Slot*, int, bool)>& visit) const {
  const NetworkParameters& P = network.parameters();
  const Stiffness& mu = P.stiffness;
  const auto X = SlotKind::Position, S = SlotKind::Scalar;
  const auto vertexOf = [&](int curve, int v) { return vertexBase_[curve] + v; };
  if (mu.pull > 0)
    for (const Pull& p : network.pulls()) {
      const RestShape& rest = network.curves()[p.curve].rest;
      const CurveLocation loc = locateOnCurve(rest, p.t);
      const Slot slots[2] = {{X, vertexOf(p.curve, rest.edgeStart(loc.edge))}, {X, vertexOf(p.curve, rest.edgeEnd(loc.edge))}};
      visit(slots, 2, false);
    }
  for (std::size_t k = 0; k < network.connections().size(); ++k) {
    const Connection& cn = network.connections()[k];
    const RestShape& ra = network.curves()[cn.curveA].rest;
    const RestShape& rb = network.curves()[cn.curveB].rest;
    const CurveLocation la = locateOnCurve(ra, state.t[2 * k]), lb = locateOnCurve(rb, state.t[2 * k + 1]);
    const Slot a0{X, vertexOf(cn.curveA, ra.edgeStart(la.edge))}, a1{X, vertexOf(cn.curveA, ra.edgeEnd(la.edge))};
    const Slot b0{X, vertexOf(cn.curveB, rb.edgeStart(lb.edge))}, b1{X, vertexOf(cn.curveB, rb.edgeEnd(lb.edge))};
    if (mu.contact > 0) {
      const Slot slots[6] = {a0, a1, b0, b1, {S, tScalar(int(k), 0)}, {S, tScalar(int(k), 1)}};
      visit(slots, 6, false);
    }
    if (cn.angle && mu.tangent > 0) {
      const Slot slots[4] = {a0, a1, b0, b1};
      visit(slots, 4, false);
    }
  }
  const double dMin = P.dMin(), dMax = P.dMax;
  for (const EdgePair& pr : pairs) {
    const auto [p0, p1] = edges_.vertices[pr.a];
    const auto [q0, q1] = edges_.vertices[pr.b];
    const double h = energy::segmentDistanceSquared(x[p0], x[p1], x[q0], x[q1], nullptr);
    if (h >= dMax * dMax || (mu.intersection <= 0 && h > dMin * dMin)) continue;
    const Slot slots[4] = {{X, p0}, {X, p1}, {X, q0}, {X, q1}};
    visit(slots, 4, shallowPair(h, dMin, dMax));
  }
}

}  // namespace cw::core
