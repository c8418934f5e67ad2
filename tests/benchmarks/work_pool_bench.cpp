// The solver's fork-join loops on our WorkPool against oneTBB (tbb::parallel_for in a task arena
// of the same size): a Newton step runs a few short loops (about 10 to 1000 us of work each), so
// what matters is the cost of one fork-join at those sizes. Each iteration is one loop of
// `tasks` tasks of `micros` microseconds of work each; args: tasks, micros, threads.
#include "core/solver/work_pool.h"

#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>

namespace {

using cw::core::WorkPool;

/** Busy work of about `micros` microseconds, not optimised away. */
void work(double micros) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::nanoseconds(static_cast<long>(micros * 1000));
  while (std::chrono::steady_clock::now() < until) benchmark::ClobberMemory();
}

void BM_ForkJoin_WorkPool(benchmark::State& state) {
  const int tasks = static_cast<int>(state.range(0));
  const double micros = static_cast<double>(state.range(1));
  WorkPool pool(static_cast<int>(state.range(2)));
  for (auto _ : state) pool.run(tasks, [&](int) { work(micros); });
}

void BM_ForkJoin_Tbb(benchmark::State& state) {
  const int tasks = static_cast<int>(state.range(0));
  const double micros = static_cast<double>(state.range(1));
  tbb::task_arena arena(static_cast<int>(state.range(2)));
  for (auto _ : state)
    arena.execute([&] { tbb::parallel_for(0, tasks, [&](int) { work(micros); }); });
}

// Solver-like loops: 8 to 64 chunks of 1 to 100 us; on 1 and 2 threads (the machine's cores).
void forkJoinArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"tasks", "us", "threads"});
  for (int threads : {1, 2})
    for (const auto& [tasks, micros] : {std::pair{8, 1}, {8, 10}, {64, 10}, {16, 100}}) b->Args({tasks, micros, threads});
  b->UseRealTime();
}

BENCHMARK(BM_ForkJoin_WorkPool)->Apply(forkJoinArgs);
BENCHMARK(BM_ForkJoin_Tbb)->Apply(forkJoinArgs);

}  // namespace
