// Newton steps of the circle-packing experiment (Table 1 of the seed paper): each benchmark
// iteration is one solver step; 500 of them are the paper's whole run, from the small start to
// the packed state, so the mean is comparable with the paper's t_avg. Second argument: the
// solver's threads (1: serial, 2: with the helper thread).
//
// BM_Cholesky*: the factorisation alone, on the Hessian of the packed state after 500 steps
// (made positive definite by a diagonal shift, same pattern).
#include "core/solver/pack_sphere.h"
#include "core/solver/supernodal_cholesky.h"
#include "core/solver/work_pool.h"

#include <Eigen/SparseCholesky>
#include <benchmark/benchmark.h>
#include <map>
#include <memory>

namespace {

using namespace cw::core;

void BM_PackSphereStep(benchmark::State& state) {
  PackSphereOptions o;
  o.curves = static_cast<int>(state.range(0));
  const PackSphereSetup set = makePackSphere(o);
  std::vector<int> all(o.curves);
  for (int i = 0; i < o.curves; ++i) all[i] = i;
  SolverSettings settings;
  settings.threads = static_cast<int>(state.range(1));
  NetworkSolver solver(*set.surface, set.network, all, settings);
  for (auto _ : state) benchmark::DoNotOptimize(solver.step());
  state.counters["dofs"] = solver.dofCount();
  state.counters["cuts"] = solver.intersectionCuts();
}

BENCHMARK(BM_PackSphereStep)
    ->ArgsProduct({{13, 21, 37, 83, 304}, {1, 2}})
    ->Iterations(500)
    ->Unit(benchmark::kMillisecond);

// What starting the live solver costs (LiveSolver::start builds one NetworkSolver; it used to
// build a second one only to check the start state): a solver over every curve of the packed
// sphere, after 500 steps.
void BM_SolverConstruction(benchmark::State& state) {
  PackSphereOptions o;
  o.curves = static_cast<int>(state.range(0));
  const PackSphereSetup set = makePackSphere(o);
  std::vector<int> all(o.curves);
  for (int i = 0; i < o.curves; ++i) all[i] = i;
  NetworkSolver packer(*set.surface, set.network, all, {});
  for (int i = 0; i < 500; ++i) packer.step();
  const Network packed = packer.network();
  for (auto _ : state) {
    NetworkSolver solver(*set.surface, packed, all, {});
    benchmark::DoNotOptimize(solver.dofCount());
  }
}
BENCHMARK(BM_SolverConstruction)->Arg(83)->Arg(304)->Unit(benchmark::kMillisecond);

// The lower triangle of the packed state's Hessian plus a diagonal that makes it dominant.
const Eigen::SparseMatrix<double>& packedHessian(int curves) {
  static std::map<int, Eigen::SparseMatrix<double>> cache;
  if (auto it = cache.find(curves); it != cache.end()) return it->second;
  PackSphereOptions o;
  o.curves = curves;
  const PackSphereSetup set = makePackSphere(o);
  std::vector<int> all(curves);
  for (int i = 0; i < curves; ++i) all[i] = i;
  NetworkSolver solver(*set.surface, set.network, all);
  solver.run(500);
  const Network& net = solver.network();
  NetworkEnergy E(net, all);
  const NetworkState s = E.stateOf(net);
  std::vector<SurfaceEval> evals(s.points.size());
  set.surface->evaluate(s.points, evals);
  std::vector<VertexFrame> frames;
  std::vector<Eigen::Vector3d> x;
  for (const SurfaceEval& e : evals) frames.push_back(makeVertexFrame(e)), x.push_back(e.x);
  const PairExemptions exempt = E.exemptions(net, s, x, {});
  const std::vector<EdgePair> pairs = findEdgePairs(E.edges(), x, x, 0.5 * net.parameters().dMax, {}, exempt);
  HessianAssembler A;
  A.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  E.evaluate(net, s, frames, pairs, &A);
  A.finish();
  Eigen::SparseMatrix<double> lower = A.lower();
  const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
  Eigen::VectorXd rowSum = Eigen::VectorXd::Zero(full.cols());
  for (int c = 0; c < full.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(full, c); it; ++it) rowSum(it.row()) += std::abs(it.value());
  for (int c = 0; c < lower.outerSize(); ++c) lower.coeffRef(c, c) += rowSum(c) + 1.0;
  lower.makeCompressed();
  return cache.emplace(curves, std::move(lower)).first->second;
}

void BM_CholeskyAnalyze(benchmark::State& state) {
  const Eigen::SparseMatrix<double>& H = packedHessian(static_cast<int>(state.range(0)));
  SupernodalCholesky chol;
  for (auto _ : state) chol.analyze(H);
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> ref;
  ref.analyzePattern(H);
  ref.factorize(H);
  state.counters["nnz_A"] = H.nonZeros();
  state.counters["nnz_L"] = chol.factorNonZeros();
  state.counters["nnz_L_eigen_amd"] = ref.matrixL().nestedExpression().nonZeros();
  state.counters["parts"] = chol.parallelParts();
  state.counters["serial_share"] = chol.serialShare();
}

void BM_CholeskyFactorize(benchmark::State& state) {
  const Eigen::SparseMatrix<double>& H = packedHessian(static_cast<int>(state.range(0)));
  SupernodalCholesky chol;
  chol.analyze(H);
  WorkPool pool(static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(chol.factorize(H.valuePtr(), &pool));
}

BENCHMARK(BM_CholeskyAnalyze)->Arg(37)->Arg(83)->Arg(304)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CholeskyFactorize)->ArgsProduct({{37, 83, 304}, {1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace
