#pragma once
#include "core/analysis/rod_energy.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace cw::core {

/** The nodes within the lowest `fraction` of the model's extent along `up`, as if it stood on a
 *  table: the default supports for static probing. Throws InputError for a zero `up` or a
 *  fraction outside (0, 1]. */
std::vector<int> defaultSupports(const RodModel& model, const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ(),
                                 double fraction = 0.05);

struct StaticOptions {
  int maxIterations = 50;  ///< per load step
  /** The load is applied in steps, as many as keep each step's linear response below a quarter
   *  radian of rotation of any edge, at most this many. */
  int maxLoadSteps = 32;
  /** Converged when the largest residual force (or moment) is below tolerance times the
   *  largest applied one. */
  double tolerance = 1e-9;
};

struct StaticSolution {
  RodState state;
  bool converged = false;
  int iterations = 0;        ///< nonlinear iterations, all load steps together
  int loadSteps = 1;
  /** Relative, as in StaticOptions::tolerance. A solve also counts as converged when a Newton
   *  step falls below the precision of the positions (1e-12 of the model's extent): for tiny
   *  loads that floor can lie above the tolerance. */
  double residual = 0.0;
  double potential = 0.0;    ///< elastic energy minus load work, N mm
};

/** Nonlinear static equilibrium of a supported rod model under dead loads. A supported node is
 *  held in place; when it is attached to a junction body, the body is clamped (position and
 *  rotation). The rest stiffness is factorised once, so many load cases (probing) share it. The
 *  load goes on in steps sized from the linear response; each step starts with quasi-Newton
 *  (limited-memory BFGS on top of the rest stiffness) and, should that stall, continues with
 *  Newton on the exact Hessian (reused for chord steps while they converge fast), with a second-order correction against the stretch that
 *  straight-line steps of turning edges cause, and a backtracking line search on the total
 *  potential. Large deflections of slender rods still take tens of iterations per load step.
 *
 *  Keeps a reference to `model`, which must outlive it. solve() is const and may run from several
 *  threads at once, each with its own Workspace (or none). */
class StaticSolver {
public:
  /** Throws InputError for an unknown node, or supports that let the model move rigidly or leave
   *  a mechanism (the supported rest stiffness is not positive definite). */
  StaticSolver(const RodModel& model, std::vector<int> supports);
  ~StaticSolver();
  StaticSolver(const StaticSolver&) = delete;
  StaticSolver& operator=(const StaticSolver&) = delete;

  /** Scratch state that solves reuse: the symbolic analysis (fill-reducing ordering and
   *  elimination tree) of the tangent stiffness, whose sparsity is the same in every state.
   *  Results do not depend on what a workspace was used for before. A workspace serves one
   *  solve at a time: give each thread its own. */
  class Workspace {
  public:
    Workspace();
    ~Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;

  private:
    friend class StaticSolver;
    struct State;
    std::unique_ptr<State> state_;
  };

  const std::vector<int>& supports() const { return supports_; }
  /** Whether DOF i is held by a support. */
  bool isFixed(int dof) const { return reducedIndex_[dof] < 0; }

  /** Solves for equilibrium. std::nullopt when `progress` asks to stop. Throws InputError for
   *  an invalid load (see rodPotential) or a load on a supported node. */
  std::optional<StaticSolution> solve(std::span<const NodalLoad> loads, const StaticOptions& options = {},
                                      const AnalysisProgress& progress = {}) const;
  /** The same, reusing `workspace` (many load cases in a row: probing). */
  std::optional<StaticSolution> solve(std::span<const NodalLoad> loads, const StaticOptions& options,
                                      const AnalysisProgress& progress, Workspace& workspace) const;

  /** Linear response at rest, K u = f, as a full DOF vector (zero at supports). */
  Eigen::VectorXd linearResponse(std::span<const NodalLoad> loads) const;

  struct Factor;

private:
  /** Newton iterations on `out.state` under `loads` until converged or maxIterations; false
   *  when cancelled. Moment work done is added to momentWork. */
  struct Start;
  struct Iteration;
  bool equilibrate(std::span<const NodalLoad> loads, double tolerance, int maxIterations,
                   const AnalysisProgress& progress, const Start& start, Workspace::State& ws, StaticSolution& out,
                   double& momentWork, int& iterations) const;
  // The phases of one iteration.
  /** The step: quasi-Newton on the rest stiffness, a chord step on the last tangent, or the
   *  exact (shifted if indefinite) tangent, factorised into the workspace. */
  Eigen::VectorXd direction(Iteration& it, const RodState& state, Workspace::State& ws) const;
  /** Scales a step down to the largest turn allowed; true when it is below the precision of
   *  the positions (converged), which `mayConverge` allows. */
  bool capStep(Eigen::VectorXd& step, bool mayConverge) const;
  Eigen::VectorXd secondOrderCorrection(const Iteration& it, const RodState& state, const Eigen::VectorXd& full,
                                        const Workspace::State& ws, double stepNorm) const;
  /** The step length along full + a correction that the Armijo rule accepts (or one below
   *  the smallest). */
  double lineSearch(const Iteration& it, const RodState& state, const Eigen::VectorXd& full,
                    const Eigen::VectorXd& correction, double slope) const;
  /** Whether the next iteration stays quasi-Newton (perhaps on a fresh Gauss-Newton tangent), or
   *  chords on the tangent. */
  void nextKind(Iteration& it, const RodState& state, Workspace::State& ws, double before, double now) const;
  /** rodGaussNewtonHessian at `state`, supported and factorised into the workspace; false when
   *  it is not positive definite. */
  bool factorizeGaussNewtonTangent(const RodState& state, std::span<const NodalLoad> loads,
                                   Workspace::State& ws) const;
  Eigen::VectorXd reduce(const Eigen::VectorXd& full) const;
  Eigen::VectorXd expand(const Eigen::VectorXd& reduced) const;
  /** The supported (reduced) part of a full Hessian. */
  Eigen::SparseMatrix<double> reduceHessian(const Eigen::SparseMatrix<double>& h) const;

  const RodModel& model_;
  std::vector<int> supports_;
  std::vector<int> reducedIndex_;
  std::vector<int> freeDofs_;
  std::vector<bool> isAngle_;
  double precision_ = 0.0;  ///< position change below which a Newton step is rounding
  std::unique_ptr<Factor> rest_;  ///< also the sparsity of the full and the reduced Hessian
};

}  // namespace cw::core
