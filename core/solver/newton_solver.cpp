#include "core/solver/newton_solver.h"

#include "core/solver/energies/segment_distance.h"
#include "core/solver/supernodal_cholesky.h"
#include "core/solver/work_pool.h"
#include "core/util/input_error.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <span>
#include <utility>

namespace cw::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kVertexChunks = 4;  // vertex (and pair) ranges of the parallel line-search work

struct RegEntry {
  int row, col;
  double value;
};

// A helper thread where there is a second core, unless the settings or, when they leave it
// open, CURVEWORK_SOLVER_THREADS=1 (for measurements) say serial.
bool useHelperThread(const SolverSettings& settings) {
  int threads = settings.threads;
  if (threads == 0)
    if (const char* env = std::getenv("CURVEWORK_SOLVER_THREADS")) threads = std::atoi(env);
  return threads != 1 && std::thread::hardware_concurrency() > 1;
}

}  // namespace

struct NetworkSolver::Internals {
  NetworkEnergy energy;
  NetworkState state;
  std::vector<VertexFrame> frames;
  std::vector<Eigen::Vector3d> positions;
  HessianAssembler assembler;
  std::vector<double> regularized;  // the Hessian's values plus the regulariser
  SupernodalCholesky ldlt;
  bool analyzed = false;
  std::optional<int> lastRegularization;
  int holdRegularization = 0;   // steps to wait before trying a weaker regulariser again
  int holdLength = 2;           // doubles with each failed try, back to 2 after a success
  std::vector<EdgePair> pairs;  // candidate barrier pairs: all pairs closer than d_max are among them
  WorkPool pool;

  Internals(const Network& n, const std::vector<int>& active, const SolverSettings& settings)
      : energy(n, active), state(energy.stateOf(n)),
        pool(useHelperThread(settings)) {}

  std::array<std::vector<SurfaceEval>, kVertexChunks> evals;  // per chunk, kept to save allocations

  // Chunk k of the vertices [0, n) for parallel loops: ranges of at least 256 vertices.
  static int vertexChunks(int n) { return std::clamp(n / 256, 1, kVertexChunks); }
  static std::pair<int, int> vertexRange(int n, int k) {
    const int chunks = vertexChunks(n);
    return {int(long(n) * k / chunks), int(long(n) * (k + 1) / chunks)};
  }

  // Frames and positions of vertices [v0, v1) of `points` (false if the surface gave non-finite
  // values); f and x have the size of points.
  bool framesOf(const EmbeddingSurface& surface, const std::vector<SurfacePoint>& points, int v0, int v1,
                std::vector<VertexFrame>& f, std::vector<Eigen::Vector3d>& x, std::vector<SurfaceEval>& buffer) const {
    buffer.resize(v1 - v0);
    surface.evaluate(std::span(points).subspan(v0, v1 - v0), buffer);
    for (int i = v0; i < v1; ++i) {
      f[i] = makeVertexFrame(buffer[i - v0]);
      x[i] = f[i].x;
      if (!f[i].x.allFinite() || !f[i].J.allFinite() || !f[i].N.allFinite()) return false;
    }
    return true;
  }
  bool computeFrames(const EmbeddingSurface& surface, const NetworkState& s, std::vector<VertexFrame>& f,
                     std::vector<Eigen::Vector3d>& x) {
    f.resize(s.points.size());
    x.resize(s.points.size());
    return framesOf(surface, s.points, 0, int(s.points.size()), f, x, evals[0]);
  }
};

NetworkSolver::NetworkSolver(const EmbeddingSurface& surface, const Network& network,
                             const std::vector<int>& activeCurves, const SolverSettings& settings)
    : surface_(surface), network_(network), settings_(settings) {
  if (surface.faceCount() != network.faceCount())
    throw InputError("the network belongs to a surface with " + std::to_string(network.faceCount()) +
                     " faces, not " + std::to_string(surface.faceCount()));
  in_ = std::make_unique<Internals>(network_, activeCurves, settings_);
  if (!in_->computeFrames(surface_, in_->state, in_->frames, in_->positions))
    throw InputError("the surface is degenerate at a curve vertex");
  const double dMax = network_.parameters().dMax;
  exempt_ = in_->energy.exemptions(network_, in_->state, in_->positions, {});
  in_->pairs = findEdgePairs(in_->energy.edges(), in_->positions, in_->positions, 0.5 * dMax, {}, exempt_);
  energy_ = in_->energy.evaluate(network_, in_->state, in_->frames, in_->pairs, nullptr);
  if (!std::isfinite(energy_.total()))
    throw InputError(std::isfinite(energy_.barrier)
                         ? "the starting configuration has degenerate curves (zero-length or doubled-back edges)"
                         : "the starting configuration has two curves closer than d_min");
  minDistance_ = energy_.minDistance;
}

NetworkSolver::~NetworkSolver() = default;

int NetworkSolver::dofCount() const { return in_->energy.layout().dofCount; }

void NetworkSolver::setPulls(const std::vector<Pull>& pulls) {
  network_.setPulls(pulls);
  energy_ = in_->energy.evaluate(network_, in_->state, in_->frames, in_->pairs, nullptr);
}

std::vector<Eigen::Vector3d> NetworkSolver::curvePositions(int curve) const {
  network_.curve(curve);  // validates the index
  return {in_->positions.begin() + in_->energy.vertexBase(curve), in_->positions.begin() + in_->energy.vertexBase(curve + 1)};
}

StepReport NetworkSolver::step() {
  Internals& I = *in_;
  const NetworkEnergy& E = I.energy;
  const DofLayout& layout = E.layout();
  const NetworkParameters& P = network_.parameters();
  StepReport r;
  r.energyBefore = r.energy = energy_.total();
  r.minDistance = energy_.minDistance;
  if (layout.dofCount == 0) {
    r.status = StepReport::Status::Converged;
    return r;
  }

  // Gradient and Hessian at the current state. The exemptions stay fixed during the step, so
  // the line search sees one continuous energy.
  exempt_ = E.exemptions(network_, I.state, I.positions, exempt_);
  const PairExemptions& exempt = exempt_;
  for (std::size_t k = 0; k < network_.connections().size(); ++k) {
    const Connection& cn = network_.connections()[k];
    I.state.tangentEdge[2 * k] = locateOnCurve(network_.curves()[cn.curveA].rest, I.state.t[2 * k]).edge;
    I.state.tangentEdge[2 * k + 1] = locateOnCurve(network_.curves()[cn.curveB].rest, I.state.t[2 * k + 1]).edge;
  }
  // The candidates of the last step's swept check cover every pair within d_max now (the state
  // lies on the checked path); new exemptions only remove pairs.
  std::vector<EdgePair> pairs;
  for (const EdgePair& p : I.pairs)
    if (!exempt.contains(p.a, p.b)) pairs.push_back(p);
  // The coupling terms first: only they can bring new entries (pairs coming within d_max), so
  // the pattern is then known and analysed on the helper thread while the curves' own terms
  // are added.
  I.assembler.begin(layout, I.frames, settings_.hessianModel);
  EnergyBreakdown e0 =
      E.evaluate(network_, I.state, I.frames, pairs, &I.assembler, nullptr, NetworkEnergy::Terms::Coupling);

  // The viscous regulariser on Euclidean displacement: J^T J per vertex; for a scale, the
  // displacement of the curve's vertices when it scales about its centroid; for a curve
  // parameter, that of the point sliding along its edge.
  std::vector<RegEntry> reg;
  for (int v = 0; v < E.vertexCount(); ++v) {
    const int d = layout.vertexDof[v];
    if (d < 0) continue;
    const Eigen::Matrix2d JtJ = I.frames[v].J.transpose() * I.frames[v].J;
    reg.push_back({d, d, JtJ(0, 0)});
    reg.push_back({d + 1, d, JtJ(1, 0)});
    reg.push_back({d + 1, d + 1, JtJ(1, 1)});
  }
  for (int c = 0; c < network_.curveCount(); ++c) {
    const int d = layout.scalarDof[E.scaleScalar(c)];
    if (d < 0) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    const int b0 = E.vertexBase(c), b1 = E.vertexBase(c + 1);
    for (int v = b0; v < b1; ++v) centroid += I.positions[v];
    centroid /= (b1 - b0);
    double sum = 0;
    for (int v = b0; v < b1; ++v) sum += (I.positions[v] - centroid).squaredNorm();
    reg.push_back({d, d, sum / (I.state.scales[c] * I.state.scales[c])});
  }
  for (std::size_t k = 0; k < network_.connections().size(); ++k)
    for (int side = 0; side < 2; ++side) {
      const int d = layout.scalarDof[E.tScalar(int(k), side)];
      if (d < 0) continue;
      const Connection& cn = network_.connections()[k];
      const int curve = side == 0 ? cn.curveA : cn.curveB;
      const RestShape& rest = network_.curves()[curve].rest;
      const CurveLocation loc = locateOnCurve(rest, I.state.t[2 * k + side]);
      const Eigen::Vector3d e = I.positions[E.vertexBase(curve) + rest.edgeEnd(loc.edge)] -
                                I.positions[E.vertexBase(curve) + rest.edgeStart(loc.edge)];
      reg.push_back({d, d, e.squaredNorm() / (rest.edgeLengths[loc.edge] * rest.edgeLengths[loc.edge])});
    }
  for (const RegEntry& q : reg) I.assembler.addEntry(q.row, q.col, 0.0);
  auto analysis = [&] { I.ldlt.analyze(I.assembler.lower()); };  // reads only the pattern
  struct Waiting {  // for the analysis on the helper, also if the evaluation throws
    WorkPool* pool;
    ~Waiting() {
      if (pool) pool->waitAsync();
    }
  } waiting{nullptr};
  if (I.assembler.commitPattern() || !I.analyzed) {
    I.pool.startAsync(analysis);
    waiting.pool = &I.pool;
  }
  const EnergyBreakdown own =
      E.evaluate(network_, I.state, I.frames, pairs, &I.assembler, &I.pool, NetworkEnergy::Terms::Curves);
  e0.bending = own.bending, e0.stretching = own.stretching, e0.scale = own.scale;
  const double energy0 = e0.total();
  if (waiting.pool) std::exchange(waiting.pool, nullptr)->waitAsync();
  if (I.assembler.finish()) analysis();  // the first assembly, or a pattern that shrank
  I.analyzed = true;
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

  // A sliding parameter at the end of an open curve whose descent points past the end is held
  // for this step (projected Newton): its row and column become the identity, its gradient 0.
  Eigen::VectorXd g = I.assembler.gradient();
  const Eigen::SparseMatrix<double>& H = I.assembler.lower();  // held rows are changed in place
  std::vector<int> held;
  for (std::size_t k = 0; k < network_.connections().size(); ++k)
    for (int side = 0; side < 2; ++side) {
      const int d = layout.scalarDof[E.tScalar(int(k), side)];
      if (d < 0) continue;
      const Connection& cn = network_.connections()[k];
      const RestShape& rest = network_.curves()[side == 0 ? cn.curveA : cn.curveB].rest;
      const double t = I.state.t[2 * k + side];
      if (!rest.closed && ((t <= 0 && g(d) > 0) || (t >= rest.length && g(d) < 0))) held.push_back(d);
    }
  if (!held.empty()) {
    std::vector<char> isHeld(layout.dofCount, 0);
    for (int d : held) isHeld[d] = 1, g(d) = 0;
    double* values = I.assembler.values();
    for (int c = 0; c < H.outerSize(); ++c)
      for (int k = H.outerIndexPtr()[c]; k < H.outerIndexPtr()[c + 1]; ++k)
        if (const int row = H.innerIndexPtr()[k]; isHeld[row] || isHeld[c]) values[k] = row == c ? 1.0 : 0.0;
  }

  // Newton direction: regularise while the factorisation shows an indefinite matrix.
  std::vector<int> regIndex(reg.size());
  for (std::size_t i = 0; i < reg.size(); ++i) regIndex[i] = I.assembler.find(reg[i].row, reg[i].col);
  // Try one decade less than last time, unless that failed recently (each failure costs a
  // factorisation).
  std::optional<int> n = I.lastRegularization;
  const bool tryWeaker = I.holdRegularization == 0;
  if (I.holdRegularization > 0) --I.holdRegularization;
  if (n && tryWeaker) n = *n - 1 >= settings_.minRegularizationExponent ? std::optional<int>(*n - 1) : std::nullopt;
  const std::optional<int> firstTry = n;
  Eigen::VectorXd dir;
  for (;;) {
    I.regularized.assign(H.valuePtr(), H.valuePtr() + H.nonZeros());
    if (n) {
      const double w = std::pow(settings_.regularizationBase, *n);
      for (std::size_t i = 0; i < reg.size(); ++i) I.regularized[regIndex[i]] += w * reg[i].value;
    }
    bool ok = I.ldlt.factorize(I.regularized.data(), &I.pool);
    ++r.factorizations;
    if (ok) {
      dir = I.ldlt.solve(-g, &I.pool);
      ok = dir.allFinite() && g.dot(dir) < 0;
    }
    if (ok) break;
    if (!n) {
      // First regularised attempt: start a few decades below the Hessian's own magnitude.
      double hmax = 0, rmax = 0;
      for (int c = 0; c < H.outerSize(); ++c) {
        const int k = I.assembler.find(c, c);
        if (k >= 0) hmax = std::max(hmax, std::abs(H.valuePtr()[k]));
      }
      for (const RegEntry& q : reg) rmax = std::max(rmax, q.value);
      const int guess = (hmax > 0 && rmax > 0)
                            ? int(std::floor(std::log(hmax / rmax) / std::log(settings_.regularizationBase))) - 6
                            : settings_.minRegularizationExponent;
      n = std::clamp(guess, settings_.minRegularizationExponent, settings_.maxRegularizationExponent);
    } else {
      n = *n + 1;
    }
    if (*n > settings_.maxRegularizationExponent) {
      r.status = StepReport::Status::Rejected;
      r.reason = "the Hessian stayed indefinite with the largest regulariser";
      return r;
    }
  }
  if (tryWeaker && firstTry != n) {  // the weaker one failed: wait longer before the next try
    I.holdRegularization = I.holdLength;
    I.holdLength = std::min(2 * I.holdLength, 32);
  } else if (tryWeaker) {
    I.holdLength = 2;
  }
  I.lastRegularization = n;
  r.regularization = n;
  const double slope = g.dot(dir);

  // Largest step: vertex motion bounded by a fraction of the curve's shortest edge, scales at
  // most halved.
  double alpha = 1.0;
  for (int c = 0; c < network_.curveCount(); ++c) {
    if (!E.curveActive(c)) continue;
    const RestShape& rest = network_.curves()[c].rest;
    const double maxStep =
        settings_.maxVertexStep * I.state.scales[c] * *std::min_element(rest.edgeLengths.begin(), rest.edgeLengths.end());
    for (int v = E.vertexBase(c); v < E.vertexBase(c + 1); ++v) {
      const int d = layout.vertexDof[v];
      if (d < 0) continue;
      const double move = (I.frames[v].J * dir.segment<2>(d)).norm();
      if (move * alpha > maxStep) alpha = maxStep / move;
    }
    const int d = layout.scalarDof[E.scaleScalar(c)];
    if (d >= 0 && dir(d) < 0) alpha = std::min(alpha, 0.5 * I.state.scales[c] / -dir(d));
  }

  NetworkState trial;
  std::vector<VertexFrame> trialFrames;
  std::vector<Eigen::Vector3d> trialX;
  auto makeTrial = [&](double a) {
    trial = I.state;
    for (int c = 0; c < network_.curveCount(); ++c) {
      const int d = layout.scalarDof[E.scaleScalar(c)];
      if (d >= 0) trial.scales[c] += a * dir(d);
    }
    for (std::size_t k = 0; k < network_.connections().size(); ++k)
      for (int side = 0; side < 2; ++side) {
        const int d = layout.scalarDof[E.tScalar(int(k), side)];
        if (d < 0) continue;
        const Connection& cn = network_.connections()[k];
        const RestShape& rest = network_.curves()[side == 0 ? cn.curveA : cn.curveB].rest;
        double t = trial.t[2 * k + side] + a * dir(d);
        if (rest.closed) {
          t = std::fmod(t, rest.length);
          if (t < 0) t += rest.length;
        } else {
          t = std::clamp(t, 0.0, rest.length);
        }
        trial.t[2 * k + side] = t;
      }
    // Each vertex traced and evaluated on its own: in ranges, in parallel.
    const int vertices = E.vertexCount();
    trialFrames.resize(vertices);
    trialX.resize(vertices);
    std::array<char, kVertexChunks> ok{};
    I.pool.run(I.vertexChunks(vertices), [&](int k) {
      const auto [v0, v1] = I.vertexRange(vertices, k);
      for (int v = v0; v < v1; ++v) {
        const int d = layout.vertexDof[v];
        if (d < 0) continue;
        const TraceResult t = surface_.trace(I.state.points[v], a * dir.segment<2>(d));
        if (t.status == TraceStatus::Stalled) return;
        trial.points[v] = t.point;
      }
      ok[k] = I.framesOf(surface_, trial.points, v0, v1, trialFrames, trialX, I.evals[k]);
    });
    return std::all_of(ok.begin(), ok.begin() + I.vertexChunks(vertices), [](char c) { return c != 0; });
  };

  // Continuous crossing check along the step: linear motion of the vertices from the current to
  // the trial positions, with each vertex's threshold raised by how far its surface path can
  // leave that chord (a quarter of |dp^T x_pp dp|, twice the quadratic estimate).
  const double dMin = P.dMin();
  for (int attempt = 0;; ++attempt) {
    if (attempt > settings_.maxBacktracks || !makeTrial(alpha)) {
      r.status = StepReport::Status::Rejected;
      r.reason = "the step could not be made free of contact";
      I.lastRegularization = (I.lastRegularization ? *I.lastRegularization : 0) + 3;
      return r;
    }
    std::vector<double> dev(E.vertexCount(), 0.0), edgeDev(E.edges().vertices.size(), 0.0);
    for (int v = 0; v < E.vertexCount(); ++v) {
      const int d = layout.vertexDof[v];
      if (d < 0) continue;
      const Eigen::Vector2d dp = alpha * dir.segment<2>(d);
      const VertexFrame& f = I.frames[v];
      dev[v] = 0.25 * (dp(0) * dp(0) * f.xuu + 2 * dp(0) * dp(1) * f.xuv + dp(1) * dp(1) * f.xvv).norm();
    }
    for (std::size_t e = 0; e < edgeDev.size(); ++e)
      edgeDev[e] = std::max(dev[E.edges().vertices[e][0]], dev[E.edges().vertices[e][1]]);
    I.pairs = findEdgePairs(E.edges(), I.positions, trialX, 0.5 * P.dMax, edgeDev, exempt, &I.pool);
    const std::vector<EdgePair>& swept = I.pairs;
    // The earliest contact over all candidate pairs, in chunks of pairs (a minimum: the same on
    // any threads).
    const int pairChunks = std::clamp(int(swept.size() / 256), 1, kVertexChunks);
    std::array<double, kVertexChunks> chunkToi;
    I.pool.run(pairChunks, [&](int k) {
      double t = 1.0;
      for (std::size_t i = swept.size() * k / pairChunks; i < swept.size() * (k + 1) / pairChunks && t > 0; ++i) {
        const EdgePair& pr = swept[i];
        const auto [p0, p1] = E.edges().vertices[pr.a];
        const auto [q0, q1] = E.edges().vertices[pr.b];
        const double d0 = std::sqrt(energy::segmentDistanceSquared(I.positions[p0], I.positions[p1], I.positions[q0],
                                                                   I.positions[q1], nullptr));
        const double target = dMin + (1 - settings_.approachFraction) * (std::min(d0, P.dMax) - dMin);
        const double threshold = target + edgeDev[pr.a] + edgeDev[pr.b];
        t = std::min(t, timeOfImpact(I.positions[p0], I.positions[p1], I.positions[q0], I.positions[q1], trialX[p0],
                                     trialX[p1], trialX[q0], trialX[q1], threshold));
      }
      chunkToi[k] = t;
    });
    const double toi = *std::min_element(chunkToi.begin(), chunkToi.begin() + pairChunks);
    if (toi >= 1.0) break;
    r.intersectionCut = true;
    // toi = 0: the chord's margin swallows the gap; a shorter step bends less.
    alpha *= toi > 0 ? toi : 0.5;
    if (toi > 0) {
      if (!makeTrial(alpha)) continue;
      break;
    }
  }

  // Backtracking (Armijo) on the energy along the traced path. Shorter steps stay on the
  // checked part of the path, so the crossing check holds for them too.
  for (int b = 0;; ++b) {
    // The swept candidates hold every pair within d_max anywhere along the checked path.
    const EnergyBreakdown et = E.evaluate(network_, trial, trialFrames, I.pairs, nullptr, &I.pool);
    const double value = et.total();
    // Equal energies up to rounding count as no increase, so converged states are not rejected.
    if (std::isfinite(value) && value <= energy0 + settings_.armijo * alpha * slope + 1e-14 * std::abs(energy0)) {
      I.state = std::move(trial);
      I.frames = std::move(trialFrames);
      I.positions = std::move(trialX);
      energy_ = et;
      E.storeState(I.state, network_);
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
    if (!makeTrial(alpha)) break;
  }
  r.status = StepReport::Status::Rejected;
  r.reason = "the line search found no decrease";
  I.lastRegularization = (I.lastRegularization ? *I.lastRegularization : 0) + 3;
  return r;
}

std::vector<StepReport> NetworkSolver::run(int maxSteps, const std::function<bool(const StepReport&)>& progress) {
  std::vector<StepReport> reports;
  int rejectedInARow = 0;
  for (int i = 0; i < maxSteps; ++i) {
    reports.push_back(step());
    const StepReport& r = reports.back();
    rejectedInARow = r.status == StepReport::Status::Rejected ? rejectedInARow + 1 : 0;
    if (progress && !progress(r)) break;
    if (r.status == StepReport::Status::Converged || rejectedInARow >= 5) break;
  }
  return reports;
}

}  // namespace cw::core
