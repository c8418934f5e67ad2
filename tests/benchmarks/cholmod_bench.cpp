// CHOLMOD (SuiteSparse 5.12, CHOLMOD 3.0.14) on the matrices of BM_Cholesky* in
// solver_bench.cpp, to decide whether our supernodal Cholesky is worth keeping: supernodal
// LL^T with its AMD or its METIS ordering; the analysis, the numeric factorisation and one solve.
// Arguments: curves, then (factorisation, solve) the BLAS's threads.
//
// CHOLMOD's supernodal factorisation runs in parallel only inside the BLAS, plus a few OpenMP
// copy loops whose num_threads(4) is fixed in Debian's build (only OMP_THREAD_LIMIT caps it).
// The BLAS's threads can be set only if it is OpenBLAS (openblas_set_num_threads); Debian's
// default libblas.so.3 is the reference BLAS, one thread: then only one thread is registered.
// The context line "blas" says which library was loaded.
#include "tests/benchmarks/packed_hessian.h"

#include <benchmark/benchmark.h>
#include <cholmod.h>
#include <dlfcn.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

using cw::bench::packedHessian;
using Sparse = Eigen::SparseMatrix<double>;

constexpr int kCurves[] = {83, 304};
constexpr int kMaxThreads = 2;                  // the machine's cores
constexpr double kMaxRelativeResidual = 1e-10;  // the matrices are diagonally dominant

// The BLAS's thread setter, if the loaded BLAS has one (found at run time: no link dependency).
using SetThreads = void (*)(int);
using GetThreads = int (*)();
SetThreads blasSetThreads() { return reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")); }

int blasThreads() {
  const auto get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  return get ? get() : 1;
}

// The threads CHOLMOD's OpenMP loops get: num_threads(CHOLMOD_OMP_NUM_THREADS) within the limit.
int openMpThreads() {
  const auto limit = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "omp_get_thread_limit"));
  return limit ? std::min(CHOLMOD_OMP_NUM_THREADS, limit()) : 1;
}

std::string blasLibrary() {
  Dl_info info{};
  void* dgemm = dlsym(RTLD_DEFAULT, "dgemm_");
  return dgemm && dladdr(dgemm, &info) && info.dli_fname ? info.dli_fname : "not found";
}

[[maybe_unused]] const bool kContextAdded = (benchmark::AddCustomContext("blas", blasLibrary()), true);

[[noreturn]] void fail(const char* what, double value) {
  std::fprintf(stderr, "cholmod_bench: %s (%g)\n", what, value);
  std::abort();
}

/** One CHOLMOD workspace, factor and solve on a lower triangle held by Eigen (viewed, not
 *  copied: CHOLMOD reads int indices, as Eigen stores them). */
class Cholmod {
public:
  Cholmod(const Sparse& lower, int ordering) : lower_(lower) {
    cholmod_start(&c_);
    c_.supernodal = CHOLMOD_SUPERNODAL;
    c_.nmethods = 1;
    c_.method[0].ordering = ordering;
    A_.nrow = A_.ncol = lower.rows();
    A_.nzmax = lower.nonZeros();
    A_.p = const_cast<int*>(lower.outerIndexPtr());
    A_.i = const_cast<int*>(lower.innerIndexPtr());
    A_.x = const_cast<double*>(lower.valuePtr());
    A_.stype = -1;  // the lower triangle of a symmetric matrix
    A_.itype = CHOLMOD_INT;
    A_.xtype = CHOLMOD_REAL;
    A_.dtype = CHOLMOD_DOUBLE;
    A_.sorted = A_.packed = 1;
    if (!cholmod_check_sparse(&A_, &c_)) fail("the matrix is not valid for CHOLMOD", c_.status);
    b_ = cholmod_allocate_dense(A_.nrow, 1, A_.nrow, CHOLMOD_REAL, &c_);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(lower.cols(), 1.0, 2.0);  // as BM_CholeskySolve
    std::copy(b.data(), b.data() + b.size(), static_cast<double*>(b_->x));
  }
  ~Cholmod() {
    for (cholmod_dense** d : {&b_, &x_, &y_, &e_}) cholmod_free_dense(d, &c_);
    cholmod_free_factor(&L_, &c_);
    cholmod_finish(&c_);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;

  void analyze() {
    cholmod_free_factor(&L_, &c_);
    L_ = cholmod_analyze(&A_, &c_);
    if (!L_ || c_.status != CHOLMOD_OK) fail("cholmod_analyze failed", c_.status);
  }
  void factorize() {
    cholmod_factorize(&A_, L_, &c_);
    if (c_.status != CHOLMOD_OK || L_->minor != L_->n) fail("cholmod_factorize failed", c_.status);
  }
  void solve() {
    if (!cholmod_solve2(CHOLMOD_A, L_, b_, nullptr, &x_, nullptr, &y_, &e_, &c_)) fail("cholmod_solve2 failed", c_.status);
  }

  /** ||A x - b|| / ||b|| of the last solve. */
  double residual() const {
    const long n = static_cast<long>(A_.nrow);
    const Eigen::Map<const Eigen::VectorXd> x(static_cast<const double*>(x_->x), n), b(static_cast<const double*>(b_->x), n);
    return (lower_.selfadjointView<Eigen::Lower>() * x - b).norm() / b.norm();
  }
  /** Analyses, factorises and solves once; aborts unless the solution solves the system. */
  void factorizeAndCheck() {
    analyze();
    factorize();
    solve();
    if (const double r = residual(); !(r < kMaxRelativeResidual)) fail("CHOLMOD's solution has a large residual", r);
  }

  /** Stored entries of L: the lower part of each supernode's block, as SupernodalCholesky
   *  counts them (factorNonZeros). Only for a supernodal analysis. */
  long storedNonZeros() const {
    const int* super = static_cast<const int*>(L_->super);
    const int* pi = static_cast<const int*>(L_->pi);
    long total = 0;
    for (std::size_t s = 0; s < L_->nsuper; ++s) {
      const long w = super[s + 1] - super[s], m = pi[s + 1] - pi[s];
      total += m * w - w * (w - 1) / 2;
    }
    return total;
  }
  const cholmod_common& common() const { return c_; }
  const cholmod_factor& factor() const { return *L_; }

private:
  const Sparse& lower_;
  cholmod_common c_{};
  cholmod_sparse A_{};
  cholmod_factor* L_ = nullptr;
  cholmod_dense *b_ = nullptr, *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;  // y_, e_: solve2's workspace
};

void setThreads(benchmark::State& state) {
  if (SetThreads set = blasSetThreads()) set(static_cast<int>(state.range(1)));
  state.counters["blas_threads"] = blasThreads();
  state.counters["omp_threads"] = openMpThreads();
}

// Each size, and each thread count the BLAS can be given.
void curvesAndThreads(benchmark::internal::Benchmark* b) {
  const int threads = blasSetThreads() ? kMaxThreads : 1;
  for (int curves : kCurves)
    for (int t = 1; t <= threads; ++t) b->Args({curves, t});
}

template <int Ordering>
void BM_CholmodAnalyze(benchmark::State& state) {
  Cholmod chol(packedHessian(static_cast<int>(state.range(0))), Ordering);
  chol.factorizeAndCheck();
  for (auto _ : state) chol.analyze();
  const cholmod_common& c = chol.common();
  state.counters["nnz_L"] = c.lnz;  // exact, before relaxed amalgamation
  state.counters["nnz_L_stored"] = chol.storedNonZeros();
  state.counters["flops"] = c.fl;
  state.counters["supernodes"] = static_cast<double>(chol.factor().nsuper);
}

template <int Ordering>
void BM_CholmodFactorize(benchmark::State& state) {
  Cholmod chol(packedHessian(static_cast<int>(state.range(0))), Ordering);
  setThreads(state);
  chol.factorizeAndCheck();
  for (auto _ : state) chol.factorize();
}

template <int Ordering>
void BM_CholmodSolve(benchmark::State& state) {
  Cholmod chol(packedHessian(static_cast<int>(state.range(0))), Ordering);
  setThreads(state);
  chol.factorizeAndCheck();
  for (auto _ : state) chol.solve();
  state.counters["residual"] = chol.residual();
}

BENCHMARK_TEMPLATE(BM_CholmodAnalyze, CHOLMOD_AMD)->Arg(83)->Arg(304)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CholmodAnalyze, CHOLMOD_METIS)->Arg(83)->Arg(304)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CholmodFactorize, CHOLMOD_AMD)->Apply(curvesAndThreads)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CholmodFactorize, CHOLMOD_METIS)->Apply(curvesAndThreads)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_CholmodSolve, CHOLMOD_AMD)->Apply(curvesAndThreads)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_CholmodSolve, CHOLMOD_METIS)->Apply(curvesAndThreads)->Unit(benchmark::kMicrosecond);

}  // namespace
