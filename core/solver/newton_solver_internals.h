#pragma once
// NetworkSolver's state and the phases of its Newton step (newton_step.cpp); private to the
// solver's two source files.
#include "core/solver/newton_solver.h"
#include "core/solver/supernodal_cholesky.h"
#include "core/solver/work_pool.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdlib>
#include <optional>
#include <span>
#include <thread>
#include <utility>
#include <vector>

namespace cw::core {
namespace solver_detail {

constexpr int kVertexChunks = 4;  // vertex (and pair) ranges of the parallel line-search work
/** Pairs per chunk of the parallel time-of-impact search, at least. */
constexpr std::size_t kPairsPerChunk = 256;

/** One entry of the viscous regulariser J^T J, before its weight mu_reg^n. */
struct RegEntry {
  int row, col;
  double value;
};

// The settings' thread count; when they leave it open, CURVEWORK_SOLVER_THREADS (for
// measurements), else every hardware thread.
inline int solverThreads(const SolverSettings& settings) {
  int threads = settings.threads;
  if (threads == 0)
    if (const char* env = std::getenv("CURVEWORK_SOLVER_THREADS")) threads = std::atoi(env);
  return threads > 0 ? threads : WorkPool::hardwareThreads();
}

/** A trial state of the line search, with its frames and positions. */
struct Trial {
  NetworkState state;
  std::vector<VertexFrame> frames;
  std::vector<Eigen::Vector3d> positions;
};

}  // namespace solver_detail

struct NetworkSolver::Internals {
  using RegEntry = solver_detail::RegEntry;
  using Trial = solver_detail::Trial;
  static constexpr int kVertexChunks = solver_detail::kVertexChunks;

  NetworkEnergy energy;
  NetworkState state;
  std::vector<VertexFrame> frames;
  std::vector<Eigen::Vector3d> positions;
  HessianAssembler assembler;
  std::vector<double> regularized;  // the Hessian's values plus the regulariser
  SupernodalCholesky ldlt;
  bool analyzed = false;
  /** The next step's pattern analysis, started on the helper when a step is accepted
   *  (startNextAnalysis) and waited for by the next assembly. */
  struct Analysis {
    Internals* self;
    void operator()() const { self->ldlt.analyze(self->assembler.lower()); }  // reads only the pattern
  } analysisTask{this};
  bool analysisInFlight = false;
  std::optional<int> lastRegularization;
  int holdRegularization = 0;   // steps to wait before trying a weaker regulariser again
  int holdLength = 2;           // doubles with each failed try, back to 2 after a success
  std::vector<EdgePair> pairs;  // candidate barrier pairs: all pairs closer than d_max are among them
  WorkPool pool;

  Internals(const Network& n, const std::vector<int>& active, const SolverSettings& settings)
      : energy(n, active), state(energy.stateOf(n)), pool(solver_detail::solverThreads(settings)) {}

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

  /** Calls f(slot, dof, curve, rest) for each sliding connection parameter that is a DOF:
   *  slot 2k + side of state.t, the curve it slides on and that curve's rest shape. */
  template <class F>
  void forEachSlidingParameter(const Network& net, F&& f) const {
    const DofLayout& layout = energy.layout();
    for (std::size_t k = 0; k < net.connections().size(); ++k)
      for (int side = 0; side < 2; ++side) {
        const int d = layout.scalarDof[energy.tScalar(int(k), side)];
        if (d < 0) continue;
        const Connection& cn = net.connections()[k];
        const int curve = side == 0 ? cn.curveA : cn.curveB;
        f(2 * k + side, d, curve, net.curves()[curve].rest);
      }
  }

  // The phases of a Newton step (newton_step.cpp), in order.
  /** Each connection side's tangent edge, fixed for the step. */
  void fixTangentEdges(const Network& net);
  /** The viscous regulariser on Euclidean displacement (section 3.5). */
  std::vector<RegEntry> regularizerEntries(const Network& net) const;
  /** Gradient and Hessian at the current state into the assembler (the pattern analysed on the
   *  helper meanwhile); returns the energy. */
  double assemble(const Network& net, const std::vector<EdgePair>& pairs, const std::vector<RegEntry>& reg,
                  HessianModel model);
  /** After an accepted step: reserves the next Hessian's pattern (the coupling terms at the new
   *  state) and, when it changed, starts its analysis on the helper, which then overlaps
   *  everything up to the next factorisation instead of the curves' own terms alone. */
  void startNextAnalysis(const Network& net);
  /** Waits for an analysis started by startNextAnalysis, if any. */
  void settleAnalysis();
  /** Holds sliding parameters at an open curve's end that the descent would push past it:
   *  their Hessian rows become the identity and their gradient entries 0. */
  void holdSlidingEnds(const Network& net, Eigen::VectorXd& g);
  /** The regularised Newton direction, or nullopt (r says why) when no regulariser helps. */
  std::optional<Eigen::VectorXd> newtonDirection(const Eigen::VectorXd& g, const std::vector<RegEntry>& reg,
                                                 const SolverSettings& settings, StepReport& r);
  /** The largest step along dir: vertices move at most a share of their curve's shortest edge,
   *  scales at most halve. */
  double largestStep(const Network& net, const Eigen::VectorXd& dir, const SolverSettings& settings) const;
  /** The state a step of `a` along dir reaches, traced on the surface; false where a trace
   *  stalls or the surface degenerates. */
  bool makeTrial(const Network& net, const EmbeddingSurface& surface, const Eigen::VectorXd& dir, double a,
                 Trial& trial);
  /** Shortens alpha until the step is free of contact (continuous check along it) and makes
   *  that trial; false (r says why) when it cannot be. */
  bool clearOfContact(const Network& net, const EmbeddingSurface& surface, const PairExemptions& exempt,
                      const Eigen::VectorXd& dir, const SolverSettings& settings, double& alpha, Trial& trial,
                      StepReport& r);
};

}  // namespace cw::core
