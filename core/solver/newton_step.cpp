// One Newton step of the network solver (seed paper, section 3.5), phase by phase.
#include "core/solver/newton_solver_internals.h"

#include "core/solver/energies/segment_distance.h"

#include <cmath>

namespace cw::core {

using solver_detail::kPairsPerChunk;

void NetworkSolver::Internals::fixTangentEdges(const Network& net) {
  for (std::size_t k = 0; k < net.connections().size(); ++k) {
    const Connection& cn = net.connections()[k];
    state.tangentEdge[2 * k] = locateOnCurve(net.curves()[cn.curveA].rest, state.t[2 * k]).edge;
    state.tangentEdge[2 * k + 1] = locateOnCurve(net.curves()[cn.curveB].rest, state.t[2 * k + 1]).edge;
  }
}

std::vector<NetworkSolver::Internals::RegEntry> NetworkSolver::Internals::regularizerEntries(const Network& net) const {
  // J^T J per vertex; for a scale, the displacement of the curve's vertices when it scales about
  // its centroid; for a curve parameter, that of the point sliding along its edge.
  const NetworkEnergy& E = energy;
  const DofLayout& layout = E.layout();
  std::vector<RegEntry> reg;
  for (int v = 0; v < E.vertexCount(); ++v) {
    const int d = layout.vertexDof[v];
    if (d < 0) continue;
    const Eigen::Matrix2d JtJ = frames[v].J.transpose() * frames[v].J;
    reg.push_back({d, d, JtJ(0, 0)});
    reg.push_back({d + 1, d, JtJ(1, 0)});
    reg.push_back({d + 1, d + 1, JtJ(1, 1)});
  }
  for (int c = 0; c < net.curveCount(); ++c) {
    const int d = layout.scalarDof[E.scaleScalar(c)];
    if (d < 0) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    const int b0 = E.vertexBase(c), b1 = E.vertexBase(c + 1);
    for (int v = b0; v < b1; ++v) centroid += positions[v];
    centroid /= (b1 - b0);
    double sum = 0;
    for (int v = b0; v < b1; ++v) sum += (positions[v] - centroid).squaredNorm();
    reg.push_back({d, d, sum / (state.scales[c] * state.scales[c])});
  }
  forEachSlidingParameter(net, [&](std::size_t slot, int d, int curve, const RestShape& rest) {
    const CurveLocation loc = locateOnCurve(rest, state.t[slot]);
    const Eigen::Vector3d e = positions[E.vertexBase(curve) + rest.edgeEnd(loc.edge)] -
                              positions[E.vertexBase(curve) + rest.edgeStart(loc.edge)];
    reg.push_back({d, d, e.squaredNorm() / (rest.edgeLengths[loc.edge] * rest.edgeLengths[loc.edge])});
  });
  return reg;
}

double NetworkSolver::Internals::assemble(const Network& net, const std::vector<EdgePair>& pairs,
                                          const std::vector<RegEntry>& reg, HessianModel model) {
  // The coupling terms first: only they can bring new entries (pairs coming within d_max), so
  // the pattern is then known and analysed on the helper thread while the curves' own terms
  // are added. Usually the analysis has been running since the last step was accepted
  // (startNextAnalysis) and the pattern has stayed what it reserved.
  const NetworkEnergy& E = energy;
  assembler.begin(E.layout(), frames, model);
  EnergyBreakdown e0 = E.evaluate(net, state, frames, pairs, &assembler, nullptr, NetworkEnergy::Terms::Coupling);
  for (const RegEntry& q : reg) assembler.addEntry(q.row, q.col, 0.0);
  struct Waiting {  // for the analysis on the helper, also if the evaluation throws
    Internals* in;
    ~Waiting() {
      if (in) in->settleAnalysis();
    }
  } waiting{this};
  if (analysisInFlight && assembler.hasPendingEntries()) settleAnalysis();  // before the pattern changes under it
  if (assembler.commitPattern() || (!analyzed && !analysisInFlight)) {
    pool.startAsync(analysisTask);
    analysisInFlight = true;
  }
  const EnergyBreakdown own = E.evaluate(net, state, frames, pairs, &assembler, &pool, NetworkEnergy::Terms::Curves);
  e0.bending = own.bending, e0.stretching = own.stretching, e0.scale = own.scale;
  std::exchange(waiting.in, nullptr)->settleAnalysis();
  if (assembler.finish()) analysisTask();  // the first assembly, or a pattern that shrank
  analyzed = true;
  return e0.total();
}

void NetworkSolver::Internals::startNextAnalysis(const Network& net) {
  // Also on one thread (the analysis then runs here), so that the patterns, and with them the
  // results, are the same for any thread count.
  if (!analyzed || analysisInFlight) return;
  // The pattern changes only when a term that must have its Hessian (all but shallow pairs) is
  // missing from it; then every term is reserved, shallow pairs included, so that those coming
  // closer later are in it already.
  struct Term {
    std::array<Slot, HessianAssembler::kMaxReserveSlots> slots;
    int count;
  };
  std::vector<Term> terms;
  bool missing = false;
  energy.couplingPattern(net, state, positions, pairs, [&](const Slot* s, int n, bool shallow) {
    Term& t = terms.emplace_back();
    std::copy(s, s + n, t.slots.begin());
    t.count = n;
    missing = missing || (!shallow && !assembler.covers(s, n));
  });
  if (!missing) return;
  for (const Term& t : terms) assembler.reserve(t.slots.data(), t.count);
  if (!assembler.commitPattern()) return;  // unchanged: the last analysis holds
  pool.startAsync(analysisTask);
  analysisInFlight = true;
}

void NetworkSolver::Internals::settleAnalysis() {
  if (!analysisInFlight) return;
  analysisInFlight = false;
  pool.waitAsync();
}

void NetworkSolver::Internals::holdSlidingEnds(const Network& net, Eigen::VectorXd& g) {
  // Projected Newton: a held parameter's row and column become the identity, its gradient 0.
  const NetworkEnergy& E = energy;
  const DofLayout& layout = E.layout();
  const Eigen::SparseMatrix<double>& H = assembler.lower();  // held rows are changed in place
  std::vector<int> held;
  forEachSlidingParameter(net, [&](std::size_t slot, int d, int, const RestShape& rest) {
    const double t = state.t[slot];
    if (!rest.closed && ((t <= 0 && g(d) > 0) || (t >= rest.length && g(d) < 0))) held.push_back(d);
  });
  if (held.empty()) return;
  std::vector<char> isHeld(layout.dofCount, 0);
  for (int d : held) isHeld[d] = 1, g(d) = 0;
  double* values = assembler.values();
  for (int c = 0; c < H.outerSize(); ++c)
    for (int k = H.outerIndexPtr()[c]; k < H.outerIndexPtr()[c + 1]; ++k)
      if (const int row = H.innerIndexPtr()[k]; isHeld[row] || isHeld[c]) values[k] = row == c ? 1.0 : 0.0;
}

namespace {

/** Decades below the Hessian's own magnitude where the first regularised attempt starts. */
constexpr int kFirstRegularizationDecadesBelow = 6;
/** Decades added to the next step's regulariser after a rejected step. */
constexpr int kRegularizationAfterRejection = 3;
/** Longest wait (steps) before a weaker regulariser is tried again after failing. */
constexpr int kMaxRegularizationHold = 32;

}  // namespace

std::optional<Eigen::VectorXd> NetworkSolver::Internals::newtonDirection(const Eigen::VectorXd& g,
                                                                         const std::vector<RegEntry>& reg,
                                                                         const SolverSettings& settings, StepReport& r) {
  const Eigen::SparseMatrix<double>& H = assembler.lower();
  std::vector<int> regIndex(reg.size());
  for (std::size_t i = 0; i < reg.size(); ++i) regIndex[i] = assembler.find(reg[i].row, reg[i].col);
  // Try one decade less than last time, unless that failed recently (each failure costs a
  // factorisation).
  std::optional<int> n = lastRegularization;
  const bool tryWeaker = holdRegularization == 0;
  if (holdRegularization > 0) --holdRegularization;
  if (n && tryWeaker) n = *n - 1 >= settings.minRegularizationExponent ? std::optional<int>(*n - 1) : std::nullopt;
  const std::optional<int> firstTry = n;
  Eigen::VectorXd dir;
  for (;;) {
    regularized.assign(H.valuePtr(), H.valuePtr() + H.nonZeros());
    if (n) {
      const double w = std::pow(settings.regularizationBase, *n);
      for (std::size_t i = 0; i < reg.size(); ++i) regularized[regIndex[i]] += w * reg[i].value;
    }
    bool ok = ldlt.factorize(regularized.data(), &pool);
    ++r.factorizations;
    if (ok) {
      dir = ldlt.solve(-g, &pool);
      ok = dir.allFinite() && g.dot(dir) < 0;
    }
    if (ok) break;
    if (!n) {
      // First regularised attempt: start a few decades below the Hessian's own magnitude.
      double hmax = 0, rmax = 0;
      for (int c = 0; c < H.outerSize(); ++c) {
        const int k = assembler.find(c, c);
        if (k >= 0) hmax = std::max(hmax, std::abs(H.valuePtr()[k]));
      }
      for (const RegEntry& q : reg) rmax = std::max(rmax, q.value);
      const int guess = (hmax > 0 && rmax > 0) ? int(std::floor(std::log(hmax / rmax) / std::log(settings.regularizationBase))) -
                                                     kFirstRegularizationDecadesBelow
                                               : settings.minRegularizationExponent;
      n = std::clamp(guess, settings.minRegularizationExponent, settings.maxRegularizationExponent);
    } else {
      n = *n + 1;
    }
    if (*n > settings.maxRegularizationExponent) {
      r.status = StepReport::Status::Rejected;
      r.reason = "the Hessian stayed indefinite with the largest regulariser";
      return std::nullopt;
    }
  }
  if (tryWeaker && firstTry != n) {  // the weaker one failed: wait longer before the next try
    holdRegularization = holdLength;
    holdLength = std::min(2 * holdLength, kMaxRegularizationHold);
  } else if (tryWeaker) {
    holdLength = 2;
  }
  lastRegularization = n;
  r.regularization = n;
  return dir;
}

double NetworkSolver::Internals::largestStep(const Network& net, const Eigen::VectorXd& dir,
                                             const SolverSettings& settings) const {
  const NetworkEnergy& E = energy;
  const DofLayout& layout = E.layout();
  double alpha = 1.0;
  for (int c = 0; c < net.curveCount(); ++c) {
    if (!E.curveActive(c)) continue;
    const RestShape& rest = net.curves()[c].rest;
    const double maxStep =
        settings.maxVertexStep * state.scales[c] * *std::min_element(rest.edgeLengths.begin(), rest.edgeLengths.end());
    for (int v = E.vertexBase(c); v < E.vertexBase(c + 1); ++v) {
      const int d = layout.vertexDof[v];
      if (d < 0) continue;
      const double move = (frames[v].J * dir.segment<2>(d)).norm();
      if (move * alpha > maxStep) alpha = maxStep / move;
    }
    const int d = layout.scalarDof[E.scaleScalar(c)];
    if (d >= 0 && dir(d) < 0) alpha = std::min(alpha, 0.5 * state.scales[c] / -dir(d));
  }
  return alpha;
}

bool NetworkSolver::Internals::makeTrial(const Network& net, const EmbeddingSurface& surface,
                                         const Eigen::VectorXd& dir, double a, Trial& trial) {
  const NetworkEnergy& E = energy;
  const DofLayout& layout = E.layout();
  trial.state = state;
  for (int c = 0; c < net.curveCount(); ++c) {
    const int d = layout.scalarDof[E.scaleScalar(c)];
    if (d >= 0) trial.state.scales[c] += a * dir(d);
  }
  forEachSlidingParameter(net, [&](std::size_t slot, int d, int, const RestShape& rest) {
    double t = trial.state.t[slot] + a * dir(d);
    if (rest.closed) {
      t = std::fmod(t, rest.length);
      if (t < 0) t += rest.length;
    } else {
      t = std::clamp(t, 0.0, rest.length);
    }
    trial.state.t[slot] = t;
  });
  // Each vertex traced and evaluated on its own: in ranges, in parallel.
  const int vertices = E.vertexCount();
  trial.frames.resize(vertices);
  trial.positions.resize(vertices);
  std::array<char, kVertexChunks> ok{};
  pool.run(vertexChunks(vertices), [&](int k) {
    const auto [v0, v1] = vertexRange(vertices, k);
    for (int v = v0; v < v1; ++v) {
      const int d = layout.vertexDof[v];
      if (d < 0) continue;
      const TraceResult t = surface.trace(state.points[v], a * dir.segment<2>(d));
      if (t.status == TraceStatus::Stalled) return;
      trial.state.points[v] = t.point;
    }
    ok[k] = framesOf(surface, trial.state.points, v0, v1, trial.frames, trial.positions, evals[k]);
  });
  return std::all_of(ok.begin(), ok.begin() + vertexChunks(vertices), [](char c) { return c != 0; });
}

bool NetworkSolver::Internals::clearOfContact(const Network& net, const EmbeddingSurface& surface,
                                              const PairExemptions& exempt, const Eigen::VectorXd& dir,
                                              const SolverSettings& settings, double& alpha, Trial& trial,
                                              StepReport& r) {
  // Linear motion of the vertices from the current to the trial positions, with each vertex's
  // threshold raised by how far its surface path can leave that chord (a quarter of
  // |dp^T x_pp dp|, twice the quadratic estimate).
  const NetworkEnergy& E = energy;
  const DofLayout& layout = E.layout();
  const NetworkParameters& P = net.parameters();
  const double dMin = P.dMin();
  for (int attempt = 0;; ++attempt) {
    if (attempt > settings.maxBacktracks || !makeTrial(net, surface, dir, alpha, trial)) {
      r.status = StepReport::Status::Rejected;
      r.reason = "the step could not be made free of contact";
      lastRegularization = (lastRegularization ? *lastRegularization : 0) + kRegularizationAfterRejection;
      return false;
    }
    std::vector<double> dev(E.vertexCount(), 0.0), edgeDev(E.edges().vertices.size(), 0.0);
    for (int v = 0; v < E.vertexCount(); ++v) {
      const int d = layout.vertexDof[v];
      if (d < 0) continue;
      const Eigen::Vector2d dp = alpha * dir.segment<2>(d);
      const VertexFrame& f = frames[v];
      dev[v] = 0.25 * (dp(0) * dp(0) * f.xuu + 2 * dp(0) * dp(1) * f.xuv + dp(1) * dp(1) * f.xvv).norm();
    }
    for (std::size_t e = 0; e < edgeDev.size(); ++e)
      edgeDev[e] = std::max(dev[E.edges().vertices[e][0]], dev[E.edges().vertices[e][1]]);
    pairs = findEdgePairs(E.edges(), positions, trial.positions, 0.5 * P.dMax, edgeDev, exempt, &pool);
    const std::vector<EdgePair>& swept = pairs;
    const std::vector<Eigen::Vector3d>& x1 = trial.positions;
    // The earliest contact over all candidate pairs, in chunks of pairs (a minimum: the same on
    // any threads).
    const int pairChunks = std::clamp(int(swept.size() / kPairsPerChunk), 1, kVertexChunks);
    std::array<double, kVertexChunks> chunkToi;
    pool.run(pairChunks, [&](int k) {
      double t = 1.0;
      for (std::size_t i = swept.size() * k / pairChunks; i < swept.size() * (k + 1) / pairChunks && t > 0; ++i) {
        const EdgePair& pr = swept[i];
        const auto [p0, p1] = E.edges().vertices[pr.a];
        const auto [q0, q1] = E.edges().vertices[pr.b];
        const double d0 =
            std::sqrt(energy::segmentDistanceSquared(positions[p0], positions[p1], positions[q0], positions[q1], nullptr));
        const double target = dMin + (1 - settings.approachFraction) * (std::min(d0, P.dMax) - dMin);
        const double threshold = target + edgeDev[pr.a] + edgeDev[pr.b];
        t = std::min(t, timeOfImpact(positions[p0], positions[p1], positions[q0], positions[q1], x1[p0], x1[p1], x1[q0],
                                     x1[q1], threshold));
      }
      chunkToi[k] = t;
    });
    const double toi = *std::min_element(chunkToi.begin(), chunkToi.begin() + pairChunks);
    if (toi >= 1.0) return true;
    r.intersectionCut = true;
    // toi = 0: the chord's margin swallows the gap; a shorter step bends less.
    alpha *= toi > 0 ? toi : 0.5;
    if (toi > 0) {
      if (!makeTrial(net, surface, dir, alpha, trial)) continue;
      return true;
    }
  }
}

StepReport NetworkSolver::step() {
  Internals& I = *in_;
  const NetworkEnergy& E = I.energy;
  StepReport r;
  r.energyBefore = r.energy = energy_.total();
  r.minDistance = energy_.minDistance;
  if (E.layout().dofCount == 0) {
    r.status = StepReport::Status::Converged;
    return r;
  }

  // Gradient and Hessian at the current state. The exemptions stay fixed during the step, so
  // the line search sees one continuous energy.
  exempt_ = E.exemptions(network_, I.state, I.positions, exempt_);
  I.fixTangentEdges(network_);
  // The candidates of the last step's swept check cover every pair within d_max now (the state
  // lies on the checked path); new exemptions only remove pairs.
  std::vector<EdgePair> pairs;
  for (const EdgePair& p : I.pairs)
    if (!exempt_.contains(p.a, p.b)) pairs.push_back(p);
  const std::vector<Internals::RegEntry> reg = I.regularizerEntries(network_);
  const double energy0 = I.assemble(network_, pairs, reg, settings_.hessianModel);
  r.gradientNorm = I.assembler.gradient().lpNorm<Eigen::Infinity>();
  if (!std::isfinite(energy0) || !I.assembler.gradient().allFinite()) {
    r.status = StepReport::Status::Rejected;
    r.reason = "non-finite energy or gradient at the current state";
    return r;
  }
  if (r.gradientNorm < settings_.gradientTolerance) {
    r.status = StepReport::Status::Converged;
    return r;
  }
  Eigen::VectorXd g = I.assembler.gradient();
  I.holdSlidingEnds(network_, g);
  const std::optional<Eigen::VectorXd> dir = I.newtonDirection(g, reg, settings_, r);
  if (!dir) return r;
  const double slope = g.dot(*dir);
  double alpha = I.largestStep(network_, *dir, settings_);
  Internals::Trial trial;
  if (!I.clearOfContact(network_, surface_, exempt_, *dir, settings_, alpha, trial, r)) return r;

  // Backtracking (Armijo) on the energy along the traced path. Shorter steps stay on the
  // checked part of the path, so the crossing check holds for them too.
  for (int b = 0;; ++b) {
    // The swept candidates hold every pair within d_max anywhere along the checked path.
    const EnergyBreakdown et = E.evaluate(network_, trial.state, trial.frames, I.pairs, nullptr, &I.pool);
    const double value = et.total();
    // Equal energies up to rounding count as no increase, so converged states are not rejected.
    if (std::isfinite(value) && value <= energy0 + settings_.armijo * alpha * slope + 1e-14 * std::abs(energy0)) {
      I.state = std::move(trial.state);
      I.frames = std::move(trial.frames);
      I.positions = std::move(trial.positions);
      energy_ = et;
      E.storeState(I.state, network_);
      I.startNextAnalysis(network_);
      minDistance_ = std::min(minDistance_, et.minDistance);
      if (r.intersectionCut) ++cuts_;
      r.status = StepReport::Status::Accepted;
      r.energy = value;
      r.stepLength = alpha;
      r.backtracks = b;
      r.minDistance = et.minDistance;
      return r;
    }
    if (b >= settings_.maxBacktracks) break;
    alpha *= 0.5;
    if (!I.makeTrial(network_, surface_, *dir, alpha, trial)) break;
  }
  r.status = StepReport::Status::Rejected;
  r.reason = "the line search found no decrease";
  I.lastRegularization = (I.lastRegularization ? *I.lastRegularization : 0) + kRegularizationAfterRejection;
  return r;
}

}  // namespace cw::core
