#pragma once
#include "core/solver/embedding_surface.h"
#include "core/solver/collision.h"
#include "core/solver/network.h"
#include "core/solver/network_energy.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cw::core {

struct SolverSettings {
  double armijo = 1e-4;            ///< sufficient decrease factor of the backtracking line search
  int maxBacktracks = 40;
  double regularizationBase = 10;  ///< mu_reg of section 3.5; the regulariser is mu_reg^n J^T J
  int minRegularizationExponent = -12;
  int maxRegularizationExponent = 30;
  /** Converged when the largest gradient entry (per DOF) is below this. */
  double gradientTolerance = 1e-10;
  /** Largest 3D move of a vertex in one step, as a fraction of the shortest scaled rest edge
   *  of its curve (a longer move could fold the curve within one step). */
  double maxVertexStep = 0.5;
  /** A step may close at most this fraction of the gap between a pair of edges and d_min (the
   *  rest is left for later steps, where the barrier sees the pair). */
  double approachFraction = 0.9;
  /** ProjectedSurface by default: see HessianModel for why the exact spring Hessian fails when
   *  a connection joins far-apart points, and why the exact surface term slows growth on
   *  curved surfaces. */
  HessianModel hessianModel = HessianModel::ProjectedSurface;
  /** Threads in all, the calling one included (1: everything on it); helper threads share the
   *  work that splits (see WorkPool). The results do not depend on it. 0 (the default) leaves
   *  it to the environment (CURVEWORK_SOLVER_THREADS), else every hardware thread. */
  int threads = 0;
};

/** What one Newton step did. */
struct StepReport {
  enum class Status {
    Accepted,   ///< a step was taken
    Converged,  ///< the gradient is below tolerance: nothing to do
    Rejected,   ///< no acceptable step (see reason); the state is unchanged
  };
  Status status = Status::Rejected;
  std::string reason;
  double energyBefore = 0, energy = 0;
  double gradientNorm = 0;            ///< largest gradient entry before the step
  double stepLength = 0;              ///< accepted fraction of the Newton step
  std::optional<int> regularization;  ///< n of mu_reg^n, when the Hessian was regularised
  int factorizations = 0;
  int backtracks = 0;
  bool intersectionCut = false;       ///< the crossing check shortened the step
  double minDistance = 0;             ///< after the step, between different curves (+inf beyond d_max)
};

/** Newton's method on the network energy (seed paper, section 3.5) in the parametric space of
 *  the surface: sparse Hessian assembled through the surface chain rule with a reused pattern,
 *  sparse LDLT, the viscous regulariser mu_reg^n J^T J added (n increased) while the
 *  factorisation shows the matrix is not positive definite, backtracking line search along
 *  surface traces (vertices glide across triangles), and the intersection-free invariant: a
 *  step is shortened before any two edges of different curves would come within d_min (with
 *  continuous checking along the step), and every accepted state has all such pairs farther
 *  apart than d_min. A failed step leaves the state untouched; the state never holds NaN.
 *
 *  The solver works on its own copy of the network; only the curves in the active set (and not
 *  locked) move. It runs step by step, so a caller can cancel between steps. */
class NetworkSolver {
public:
  /** Throws InputError for an active curve index that is not a curve, a surface whose face
   *  count differs from the network's, or a starting state that violates the invariant or
   *  has infinite energy. */
  NetworkSolver(const EmbeddingSurface& surface, const Network& network, const std::vector<int>& activeCurves,
                const SolverSettings& settings = {});
  ~NetworkSolver();

  StepReport step();
  /** Up to maxSteps steps; stops early when converged, or when `progress` (called after each
   *  step) returns false. Returns the reports of the steps taken. */
  std::vector<StepReport> run(int maxSteps, const std::function<bool(const StepReport&)>& progress = {});

  const Network& network() const { return network_; }
  /** Replaces the pulls (e.g. while a user drags); validated like Network::setPulls. */
  void setPulls(const std::vector<Pull>& pulls);
  /** Replaces every curve's target scale (one entry per curve; nullopt: none), as a packing
   *  does after each step when the targets follow a sizing field; validated like
   *  Network::setTargetScale, all or nothing. */
  void setTargetScales(const std::vector<std::optional<double>>& targets);
  EnergyBreakdown energy() const { return energy_; }
  int dofCount() const;
  /** Threads the steps run on, the calling one included. */
  int threads() const;
  /** Steps the crossing check has shortened so far. */
  int intersectionCuts() const { return cuts_; }
  /** Smallest distance between edges of different curves (closer than d_max) in any accepted
   *  state so far, including the start; +inf if no pair ever came within d_max. */
  double minCurveDistance() const { return minDistance_; }
  /** Current 3D positions of a curve's vertices. */
  std::vector<Eigen::Vector3d> curvePositions(int curve) const;

private:
  struct Internals;
  const EmbeddingSurface& surface_;
  Network network_;
  SolverSettings settings_;
  std::unique_ptr<Internals> in_;
  PairExemptions exempt_;  ///< barrier exemptions at connections, kept with hysteresis
  EnergyBreakdown energy_;
  int cuts_ = 0;
  double minDistance_;
};

}  // namespace cw::core
