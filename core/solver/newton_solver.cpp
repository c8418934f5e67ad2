#include "core/solver/newton_solver.h"

#include "core/solver/newton_solver_internals.h"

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

int NetworkSolver::threads() const { return in_->pool.threads(); }

void NetworkSolver::setPulls(const std::vector<Pull>& pulls) {
  network_.setPulls(pulls);
  energy_ = in_->energy.evaluate(network_, in_->state, in_->frames, in_->pairs, nullptr);
}

void NetworkSolver::setTargetScales(const std::vector<std::optional<double>>& targets) {
  if (int(targets.size()) != network_.curveCount())
    throw InputError("target scales: " + std::to_string(targets.size()) + " values for " +
                     std::to_string(network_.curveCount()) + " curves");
  Network next = network_;
  for (int i = 0; i < next.curveCount(); ++i) next.setTargetScale(i, targets[i]);
  network_ = std::move(next);
  energy_ = in_->energy.evaluate(network_, in_->state, in_->frames, in_->pairs, nullptr);
}

std::vector<Eigen::Vector3d> NetworkSolver::curvePositions(int curve) const {
  network_.curve(curve);  // validates the index
  return {in_->positions.begin() + in_->energy.vertexBase(curve), in_->positions.begin() + in_->energy.vertexBase(curve + 1)};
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
