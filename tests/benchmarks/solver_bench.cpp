// Newton steps of the circle-packing experiment (Table 1 of the seed paper): each benchmark
// iteration is one solver step; 500 of them are the paper's whole run, from the small start to
// the packed state, so the mean is comparable with the paper's t_avg.
#include "core/solver/pack_sphere.h"

#include <benchmark/benchmark.h>
#include <memory>

namespace {

void BM_PackSphereStep(benchmark::State& state) {
  cw::core::PackSphereOptions o;
  o.curves = static_cast<int>(state.range(0));
  const cw::core::PackSphereSetup set = cw::core::makePackSphere(o);
  std::vector<int> all(o.curves);
  for (int i = 0; i < o.curves; ++i) all[i] = i;
  cw::core::NetworkSolver solver(*set.surface, set.network, all);
  for (auto _ : state) benchmark::DoNotOptimize(solver.step());
  state.counters["dofs"] = solver.dofCount();
  state.counters["cuts"] = solver.intersectionCuts();
}

BENCHMARK(BM_PackSphereStep)->Arg(13)->Arg(21)->Arg(37)->Arg(83)->Arg(304)->Iterations(500)->Unit(benchmark::kMillisecond);

}  // namespace
