#include "core/analysis/rod_statics.h"

#include "core/analysis/rest_quasi_newton.h"
#include "core/util/input_error.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cw::core {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Ldlt = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

struct StaticSolver::Factor {
  SparseMatrix select;  // reduced x full
  Ldlt ldlt;            // the supported rest stiffness
  // Every Hessian has the sparsity of the rest stiffness (the elements' local blocks in full,
  // structural zeros too): its compressed pattern, and the supported part of it with, per
  // entry, where its value sits in the full matrix.
  std::vector<int> fullOuter, fullInner;
  SparseMatrix reduced;
  std::vector<int> gather;
  double energy = 0.0;       // at rest: zero but for rounding
  Eigen::VectorXd gradient;
};

struct StaticSolver::Workspace::State {
  Ldlt tangent;
  std::vector<int> outer, inner;  // the pattern `tangent` was analysed for
  bool analysed = false;

  /** Factorises `m` into `tangent`, reusing the symbolic analysis while the pattern stays the
   *  same (the numeric factorisation does not depend on what was factorised before). */
  void factorize(const SparseMatrix& m);
};

StaticSolver::Workspace::Workspace() : state_(std::make_unique<State>()) {}
StaticSolver::Workspace::~Workspace() = default;
StaticSolver::Workspace::Workspace(Workspace&&) noexcept = default;
StaticSolver::Workspace& StaticSolver::Workspace::operator=(Workspace&&) noexcept = default;

/** Where a load step starts: the applied generalised forces' largest entry, and the potential
 *  and gradient at the starting state when already known. */
struct StaticSolver::Start {
  double scale = 0.0;
  const Eigen::VectorXd* gradient = nullptr;
  double potential = 0.0;
};

namespace {

bool positiveDefinite(const Ldlt& f) {
  if (f.info() != Eigen::Success) return false;
  const Eigen::VectorXd d = f.vectorD();
  return d.size() == 0 || d.minCoeff() > 1e-13 * d.cwiseAbs().maxCoeff();
}

bool hasPattern(const SparseMatrix& m, const std::vector<int>& outer, const std::vector<int>& inner) {
  return m.isCompressed() && static_cast<std::size_t>(m.outerSize()) + 1 == outer.size() &&
         static_cast<std::size_t>(m.nonZeros()) == inner.size() &&
         std::equal(outer.begin(), outer.end(), m.outerIndexPtr()) &&
         std::equal(inner.begin(), inner.end(), m.innerIndexPtr());
}

}  // namespace

void StaticSolver::Workspace::State::factorize(const SparseMatrix& m) {
  if (!analysed || !hasPattern(m, outer, inner)) {
    tangent.analyzePattern(m);
    outer.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1);
    inner.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
    analysed = m.isCompressed();
  }
  tangent.factorize(m);
}

std::vector<int> defaultSupports(const RodModel& model, const Eigen::Vector3d& up, double fraction) {
  if (!up.allFinite() || up.norm() == 0.0) throw InputError("the up direction must be a non-zero vector");
  if (!(fraction > 0.0 && fraction <= 1.0)) throw InputError("the support fraction must lie in (0, 1]");
  const Eigen::Vector3d u = up.normalized();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const RodNode& n : model.nodes()) {
    lo = std::min(lo, u.dot(n.rest));
    hi = std::max(hi, u.dot(n.rest));
  }
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(model.nodes().size()); ++i)
    if (u.dot(model.nodes()[i].rest) <= lo + fraction * (hi - lo)) out.push_back(i);
  return out;
}

StaticSolver::StaticSolver(const RodModel& model, std::vector<int> supports)
    : model_(model), supports_(std::move(supports)), rest_(std::make_unique<Factor>()) {
  const int n = model.dofCount();
  std::vector<bool> fixed(n, false);
  for (int s : supports_) {
    if (s < 0 || s >= static_cast<int>(model.nodes().size())) {
      std::ostringstream msg;
      msg << "support at node " << s << ", but the model has " << model.nodes().size() << " nodes";
      throw InputError(msg.str());
    }
    const RodNode& node = model.nodes()[s];
    const int first = node.body < 0 ? node.dof : model.bodies()[node.body].dof;
    for (int k = 0; k < (node.body < 0 ? 3 : 6); ++k) fixed[first + k] = true;
  }
  // The supports must stop all six rigid motions: their restriction to the held DOFs has rank 6.
  Eigen::MatrixXd q = rigidMotions(model);
  for (int k = 0; k < 6; ++k) q.col(k).normalize();
  Eigen::MatrixXd held = Eigen::MatrixXd::Zero(6, 6);
  for (int i = 0; i < n; ++i)
    if (fixed[i]) held += q.row(i).transpose() * q.row(i);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(held).eigenvalues();
  if (ev.maxCoeff() <= 0.0 || ev.minCoeff() < 1e-10 * ev.maxCoeff())
    throw InputError("the supports do not hold the network: it can still move as a rigid body");

  reducedIndex_.assign(n, -1);
  for (int i = 0; i < n; ++i)
    if (!fixed[i]) {
      reducedIndex_[i] = static_cast<int>(freeDofs_.size());
      freeDofs_.push_back(i);
    }
  isAngle_.assign(n, false);
  for (const RodEdge& e : model.edges()) isAngle_[e.dof] = true;
  for (const RodBody& b : model.bodies())
    for (int k = 3; k < 6; ++k) isAngle_[b.dof + k] = true;
  double extent = 0.0;
  for (const RodNode& node : model.nodes()) extent = std::max(extent, node.rest.lpNorm<Eigen::Infinity>());
  precision_ = 1e-12 * std::max(extent, model.segmentLength());

  std::vector<Eigen::Triplet<double>> sel;
  for (int r = 0; r < static_cast<int>(freeDofs_.size()); ++r) sel.emplace_back(r, freeDofs_[r], 1.0);
  rest_->select.resize(static_cast<int>(freeDofs_.size()), n);
  rest_->select.setFromTriplets(sel.begin(), sel.end());

  SparseMatrix k;
  rest_->energy = rodEnergy(model, restState(model), {}, &rest_->gradient, &k);
  k.makeCompressed();
  rest_->fullOuter.assign(k.outerIndexPtr(), k.outerIndexPtr() + k.outerSize() + 1);
  rest_->fullInner.assign(k.innerIndexPtr(), k.innerIndexPtr() + k.nonZeros());
  const int nr = static_cast<int>(freeDofs_.size());
  SparseMatrix& kr = rest_->reduced;
  kr.resize(nr, nr);
  for (int c = 0; c < nr; ++c) {
    kr.startVec(c);
    const int j = freeDofs_[c];
    for (int p = k.outerIndexPtr()[j]; p < k.outerIndexPtr()[j + 1]; ++p)
      if (const int r = reducedIndex_[k.innerIndexPtr()[p]]; r >= 0) {  // rows ascend, and so do their indices
        kr.insertBack(r, c) = k.valuePtr()[p];
        rest_->gather.push_back(p);
      }
  }
  kr.finalize();
  rest_->ldlt.compute(kr);
  if (!positiveDefinite(rest_->ldlt))
    throw InputError("the supported network is a mechanism: its stiffness is singular");
}

bool StaticSolver::factorizeGaussNewtonTangent(const RodState& state, std::span<const NodalLoad> loads,
                                               Workspace::State& ws) const {
  SparseMatrix h;
  rodGaussNewtonHessian(model_, state, loads, h);
  ws.factorize(reduceHessian(h));
  return positiveDefinite(ws.tangent);
}

SparseMatrix StaticSolver::reduceHessian(const SparseMatrix& h) const {
  if (!hasPattern(h, rest_->fullOuter, rest_->fullInner)) return rest_->select * h * rest_->select.transpose();
  SparseMatrix hr = rest_->reduced;
  double* to = hr.valuePtr();
  const double* from = h.valuePtr();
  for (std::size_t p = 0; p < rest_->gather.size(); ++p) to[p] = from[rest_->gather[p]];
  return hr;
}

StaticSolver::~StaticSolver() = default;

Eigen::VectorXd StaticSolver::reduce(const Eigen::VectorXd& full) const { return rest_->select * full; }
Eigen::VectorXd StaticSolver::expand(const Eigen::VectorXd& reduced) const { return rest_->select.transpose() * reduced; }

Eigen::VectorXd StaticSolver::linearResponse(std::span<const NodalLoad> loads) const {
  Eigen::VectorXd g;
  rodPotential(model_, restState(model_), {}, loads, &g);
  return expand(rest_->ldlt.solve(-reduce(g)));
}

std::optional<StaticSolution> StaticSolver::solve(std::span<const NodalLoad> loads, const StaticOptions& options,
                                                  const AnalysisProgress& progress) const {
  Workspace workspace;
  return solve(loads, options, progress, workspace);
}

std::optional<StaticSolution> StaticSolver::solve(std::span<const NodalLoad> loads, const StaticOptions& options,
                                                  const AnalysisProgress& progress, Workspace& workspace) const {
  if (options.maxIterations < 1 || !(options.tolerance > 0) || options.maxLoadSteps < 1)
    throw InputError("invalid static solver options");
  for (const NodalLoad& l : loads) {
    if (l.node < 0 || l.node >= static_cast<int>(model_.nodes().size())) continue;  // rodPotential names it
    const RodNode& node = model_.nodes()[l.node];
    if (isFixed(node.body < 0 ? node.dof : model_.bodies()[node.body].dof)) {
      std::ostringstream msg;
      msg << "load at node " << l.node << ", which is held by a support";
      throw InputError(msg.str());
    }
  }
  // Load steps: as many as keep the linear response of each below a quarter radian of edge
  // turn, so that large deflections are followed rather than jumped at. The gradient at rest is
  // also the applied generalised forces (the elastic one vanishes there), and where a single
  // step starts.
  const RodState rest = restState(model_);
  Eigen::VectorXd restGradient;  // the elastic part is the same for every load case
  const double restPotential = rest_->energy + rodPotential(model_, rest, {}, loads, &restGradient, nullptr, RodTerms::None);
  restGradient += rest_->gradient;
  const Eigen::VectorXd restReduced = reduce(restGradient);
  const double appliedScale = restReduced.lpNorm<Eigen::Infinity>();
  const std::vector<Eigen::Vector3d> u = nodeDisplacements(model_, expand(rest_->ldlt.solve(-restReduced)));
  double turn = 0.0;
  for (const RodEdge& e : model_.edges()) turn = std::max(turn, (u[e.b] - u[e.a]).norm() / e.restLength);
  const int steps = std::clamp(static_cast<int>(std::ceil(turn / 0.25)), 1, options.maxLoadSteps);

  StaticSolution out;
  out.state = rest;
  double momentWork = 0.0;
  std::vector<NodalLoad> scaled(loads.begin(), loads.end());
  for (int k = 1; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    for (std::size_t i = 0; i < scaled.size(); ++i) {
      scaled[i].force = f * loads[i].force;
      scaled[i].moment = f * loads[i].moment;
    }
    const AnalysisProgress inner = progress ? AnalysisProgress([&](double x) { return progress((k - 1 + x) / steps); })
                                            : AnalysisProgress();
    // Intermediate steps only need to be close; the last one is solved to the tolerance.
    const double tol = k == steps ? options.tolerance : std::max(options.tolerance, 1e-4);
    int iterations = 0;
    Start start{.scale = f * appliedScale};
    if (steps == 1) {  // scaled == loads, and the state is the rest state
      start.gradient = &restGradient;
      start.potential = restPotential;
    }
    if (!equilibrate(scaled, tol, options.maxIterations, inner, start, *workspace.state_, out, momentWork,
                     iterations))
      return std::nullopt;
    out.iterations += iterations;
    if (!out.converged && k < steps) break;
  }
  double work = momentWork;
  for (const NodalLoad& l : loads) work += l.force.dot(out.state.positions[l.node] - model_.nodes()[l.node].rest);
  out.potential = rodEnergy(model_, out.state, {}) - work;
  out.loadSteps = steps;
  return out;
}

namespace {

// Tuning of the iterations of a load step.
/** Steps are capped so that no edge, twist or body turns by more than this (radians): a far-off
 *  predictor then cannot throw the rods into a tangle, while large overall motions still go in
 *  few steps. */
constexpr double kMaxTurnPerStep = 0.5;
/** Quasi-Newton (on the rest stiffness, then on a Gauss-Newton tangent) goes on while it halves
 *  the residual at least every kQuasiStallSteps steps, and for at most kMaxQuasiSteps: an exact
 *  tangent costs about eighteen gradients (83 against 4.6 ms on pack-sphere 83, bench_analysis
 *  BM_Rod*_PackSphere83). */
constexpr double kQuasiProgress = 0.5;
constexpr int kQuasiStallSteps = 3;
constexpr int kMaxQuasiSteps = 30;
/** Gauss-Newton tangents a load step may factorise for its quasi-Newton: one after the first
 *  step, one more should that stall. */
constexpr int kMaxGaussNewtonTangents = 2;
/** Chord steps on the last exact tangent go on while each cuts the residual by this factor. */
constexpr double kChordProgress = 0.25;
/** Armijo's sufficient decrease, and the step length below which the line search gives up. */
constexpr double kArmijo = 1e-4;
constexpr double kMinStepLength = 1e-10;

}  // namespace

/** What the iterations of one load step carry from one to the next. */
struct StaticSolver::Iteration {
  Iteration(std::span<const NodalLoad> l, const Ldlt& rest) : loads(l), quasiNewton(rest) {}
  std::span<const NodalLoad> loads;
  Eigen::VectorXd g, gr;  // gradient of the potential, in full and reduced
  double pi = 0.0;        // the potential
  double forceScale = 1.0;
  bool quasi = true;         // quasi-Newton (see RestQuasiNewton), else the exact tangent
  bool haveTangent = false;  // the workspace holds a usable factorised tangent (chord steps)
  RestQuasiNewton<Ldlt> quasiNewton;
  int quasiSteps = 0, sinceProgress = 0, gaussNewtonTangents = 0;
  double best = std::numeric_limits<double>::infinity();
};

Eigen::VectorXd StaticSolver::direction(Iteration& it, const RodState& state, Workspace::State& ws) const {
  if (it.quasi) return it.quasiNewton.direction(it.gr);
  // A chord step on the last tangent removes most of the stretch that a straight-line step of
  // turning edges leaves behind, at the price of one back-substitution.
  if (it.haveTangent) return ws.tangent.solve(-it.gr);
  SparseMatrix h;
  rodPotential(model_, state, {}, it.loads, nullptr, &h);
  const SparseMatrix hr = reduceHessian(h);
  ws.factorize(hr);
  // Past a limit point the tangent is indefinite: shift it until it is a descent metric.
  double shift = 1e-8 * hr.diagonal().cwiseAbs().maxCoeff();
  for (int tries = 0; !positiveDefinite(ws.tangent) && tries < 8; ++tries, shift *= 100.0) {
    SparseMatrix id(hr.rows(), hr.cols());
    id.setIdentity();
    ws.factorize(hr + shift * id);
  }
  it.haveTangent = positiveDefinite(ws.tangent);
  return it.haveTangent ? Eigen::VectorXd(ws.tangent.solve(-it.gr)) : Eigen::VectorXd(rest_->ldlt.solve(-it.gr));
}

bool StaticSolver::capStep(Eigen::VectorXd& step, bool mayConverge) const {
  double maxMove = 0.0, maxTurn = 0.0;
  for (int r = 0; r < step.size(); ++r) {
    double& worst = isAngle_[freeDofs_[r]] ? maxTurn : maxMove;
    worst = std::max(worst, std::abs(step[r]));
  }
  if (mayConverge && maxMove <= precision_ && maxTurn <= 1e-12) return true;
  const std::vector<Eigen::Vector3d> u = nodeDisplacements(model_, expand(step));
  for (const RodEdge& e : model_.edges()) maxTurn = std::max(maxTurn, (u[e.b] - u[e.a]).norm() / e.restLength);
  if (maxTurn > kMaxTurnPerStep) step *= kMaxTurnPerStep / maxTurn;
  return false;
}

Eigen::VectorXd StaticSolver::secondOrderCorrection(const Iteration& it, const RodState& state,
                                                    const Eigen::VectorXd& full, const Workspace::State& ws,
                                                    double stepNorm) const {
  // A straight-line step lengthens the edges it turns, by a term quadratic in the step. One
  // back-substitution at the trial point, c = -H^-1 g(x + d), and the curved search path
  // a d + a^2 c cancel that term (geodesic acceleration).
  Eigen::VectorXd gt;
  rodPotential(model_, state, full, it.loads, &gt);
  const Eigen::VectorXd c = ws.tangent.solve(-reduce(gt));
  if (c.allFinite() && c.norm() < stepNorm) return expand(c);
  return Eigen::VectorXd::Zero(full.size());
}

double StaticSolver::lineSearch(const Iteration& it, const RodState& state, const Eigen::VectorXd& full,
                                const Eigen::VectorXd& correction, double slope) const {
  const auto path = [&](double a) { return Eigen::VectorXd(a * full + a * a * correction); };
  // Backtracking (Armijo) on the potential; the slack absorbs rounding once converged.
  const double slack = 1e-13 * (std::abs(it.pi) + it.forceScale * full.lpNorm<Eigen::Infinity>());
  double alpha = 1.0, trial = rodPotential(model_, state, path(1.0), it.loads);
  while (trial > it.pi + kArmijo * alpha * slope + slack && alpha > kMinStepLength) {
    alpha *= 0.5;
    trial = rodPotential(model_, state, path(alpha), it.loads);
  }
  return alpha;
}

void StaticSolver::nextKind(Iteration& it, const RodState& state, Workspace::State& ws, double before,
                            double now) const {
  // The first step, on the rest stiffness, is the linear response; the residual it leaves is
  // mostly the stretching of edges that a straight-line step turns. The Gauss-Newton tangent
  // there follows the turned edges, and quasi-Newton on it converges superlinearly. Single
  // steps may not shrink the residual, so quasi-Newton is given a few steps to halve it; when
  // it stalls, a fresh Gauss-Newton tangent, then the exact one. Chord steps stop at the first
  // slow step.
  if (it.quasi) {
    if (it.quasiSteps == 0) it.best = before;
    ++it.quasiSteps;
    if (now < kQuasiProgress * it.best) {
      it.best = now;
      it.sinceProgress = 0;
    } else {
      ++it.sinceProgress;
    }
    const bool stalled = it.sinceProgress >= kQuasiStallSteps || it.quasiSteps >= kMaxQuasiSteps;
    if ((it.quasiSteps == 1 || stalled) && it.gaussNewtonTangents < kMaxGaussNewtonTangents) {
      ++it.gaussNewtonTangents;
      if (factorizeGaussNewtonTangent(state, it.loads, ws)) {
        it.quasiNewton.restart(ws.tangent);
        it.sinceProgress = 0;
        it.best = now;
        return;
      }
      it.quasiNewton.restart(rest_->ldlt);  // the workspace's factor is not usable
    }
    if (stalled) it.quasi = false;
  } else if (it.haveTangent && now > kChordProgress * before) {
    it.haveTangent = false;
  }
}

bool StaticSolver::equilibrate(std::span<const NodalLoad> loads, double tolerance, int maxIterations,
                               const AnalysisProgress& progress, const Start& start, Workspace::State& ws,
                               StaticSolution& out, double& momentWork, int& iterations) const {
  Iteration it(loads, rest_->ldlt);
  if (start.gradient) {
    it.g = *start.gradient;
    it.pi = start.potential;
  } else {
    it.pi = rodPotential(model_, out.state, {}, loads, &it.g);
  }
  it.gr = reduce(it.g);
  out.converged = false;
  if (start.scale == 0.0) {
    out.converged = it.gr.lpNorm<Eigen::Infinity>() == 0.0;
    out.residual = 0.0;
    if (out.converged) return true;
  }
  it.forceScale = start.scale > 0 ? start.scale : 1.0;
  for (int n = 0;; ++n) {
    out.residual = it.gr.lpNorm<Eigen::Infinity>() / it.forceScale;
    iterations = n;
    if (out.residual <= tolerance) {
      out.converged = true;
      return true;
    }
    if (n >= maxIterations) return true;
    if (progress && !progress(static_cast<double>(n) / maxIterations)) return false;

    const bool quasi = it.quasi, exact = !quasi && !it.haveTangent;
    Eigen::VectorXd step = direction(it, out.state, ws);
    // A step of a tangent below the precision of the positions means converged.
    if (capStep(step, !quasi)) {
      out.converged = true;
      return true;
    }
    const double slope = it.gr.dot(step);
    const Eigen::VectorXd full = expand(step);
    const Eigen::VectorXd correction =
        quasi || !it.haveTangent || !(slope < 0.0) ? Eigen::VectorXd::Zero(full.size())
                                : secondOrderCorrection(it, out.state, full, ws, step.norm());
    const double alpha = slope < 0.0 ? lineSearch(it, out.state, full, correction, slope) : 0.0;
    if (alpha <= kMinStepLength) {  // no descent: try a fresh exact tangent before giving up
      if (exact) return true;
      it.quasi = it.haveTangent = false;
      continue;
    }
    const Eigen::VectorXd taken = alpha * full + alpha * alpha * correction;
    out.state = applyIncrement(model_, out.state, taken);
    for (const NodalLoad& l : loads) {
      const RodNode& node = model_.nodes()[l.node];
      if (node.body >= 0) momentWork += l.moment.dot(taken.segment<3>(model_.bodies()[node.body].dof + 3));
    }
    const double before = it.gr.lpNorm<Eigen::Infinity>();
    it.pi = rodPotential(model_, out.state, {}, loads, &it.g);
    Eigen::VectorXd gr = reduce(it.g);
    if (quasi) it.quasiNewton.update(reduce(taken), gr - it.gr);
    it.gr = std::move(gr);
    nextKind(it, out.state, ws, before, it.gr.lpNorm<Eigen::Infinity>());
  }
}

}  // namespace cw::core
