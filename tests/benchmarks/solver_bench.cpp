// Newton steps of the circle-packing experiment (Table 1 of the seed paper): each benchmark
// iteration is one solver step; 500 of them are the paper's whole run, from the small start to
// the packed state, so the mean is comparable with the paper's t_avg. Second argument: the
// solver's threads (1: serial, 2: with the helper thread).
//
// BM_Cholesky*: the analysis, factorisation and one solve alone, on the Hessian of the packed
// state after 500 steps (made positive definite by a diagonal shift, same pattern); CHOLMOD on
// the same matrices: cholmod_bench.cpp.
#include "core/solver/pack_sphere.h"
#include "core/solver/supernodal_cholesky.h"
#include "core/solver/work_pool.h"
#include "tests/benchmarks/packed_hessian.h"

#include <Eigen/SparseCholesky>
#include <benchmark/benchmark.h>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace {

using namespace cw::core;
using cw::bench::packedHessian;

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

// One solve with the factor; the setup checks that it solves the system (as cholmod_bench does).
void BM_CholeskySolve(benchmark::State& state) {
  constexpr double kMaxRelativeResidual = 1e-10;  // the matrix is diagonally dominant
  const Eigen::SparseMatrix<double>& H = packedHessian(static_cast<int>(state.range(0)));
  SupernodalCholesky chol;
  chol.analyze(H);
  WorkPool pool(static_cast<int>(state.range(1)));
  if (!chol.factorize(H.valuePtr(), &pool)) std::abort();
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(H.cols(), 1.0, 2.0);
  const Eigen::VectorXd x = chol.solve(b, &pool);
  const double residual = (H.selfadjointView<Eigen::Lower>() * x - b).norm() / b.norm();
  if (!(residual < kMaxRelativeResidual)) {
    std::fprintf(stderr, "BM_CholeskySolve: relative residual %g\n", residual);
    std::abort();
  }
  for (auto _ : state) benchmark::DoNotOptimize(chol.solve(b, &pool));
  state.counters["residual"] = residual;
}

BENCHMARK(BM_CholeskyAnalyze)->Arg(37)->Arg(83)->Arg(304)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CholeskyFactorize)->ArgsProduct({{37, 83, 304}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CholeskySolve)->ArgsProduct({{37, 83, 304}, {1, 2}})->Unit(benchmark::kMicrosecond);

}  // namespace
