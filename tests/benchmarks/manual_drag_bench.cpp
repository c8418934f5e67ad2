// Interactive editing speed (issue: manual layout): a neighbourhood of 20 circles of 39
// vertices (79 DOFs each) on the bunny, one of them dragged by the pull energy, as the
// Manual Layout mode's Select tool does. One benchmark iteration is one Newton step.
#include "core/mesh/mesh_import.h"
#include "core/solver/curve_placement.h"
#include "core/solver/network_queries.h"
#include "core/solver/newton_solver.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"

#include <benchmark/benchmark.h>
#include <random>

using namespace cw::core;

namespace {

struct Scene {
  LimitSurface surface{importMesh(std::string(CURVEWORK_RESOURCES_DIR) + "/samples/bunny.obj").mesh};
  LimitSurfaceEmbedding embedding{surface};
  Network network{surface.faceCount()};

  Scene() {
    NetworkParameters p;
    p.rodRadius = 0.0025 * surface.scale();
    p.dMax = 2 * p.rodRadius;
    p.connectionClearance = 4 * p.rodRadius;
    network.setParameters(p);
    // 20 circles on the bunny's back, far enough apart to start clear of each other: accept a
    // random centre when it is two diameters from every accepted one.
    const double size = 0.05 * surface.scale();
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> face(0, surface.faceCount() - 1);
    std::vector<Eigen::Vector3d> centres;
    const auto circle = regularPolygon(39);
    while (network.curveCount() < 20) {
      const SurfacePoint c{face(rng), 1.0 / 3, 1.0 / 3};
      const Eigen::Vector3d x = surface.position(c);
      if (x.y() < 3.0) continue;  // the upper body: one neighbourhood
      bool clear = true;
      for (const auto& q : centres) clear = clear && (q - x).norm() > 2.2 * size;
      if (!clear) continue;
      try {
        EmbeddedCurve curve = makeEmbeddedCurve(embedding, c, surface.evaluate(c).xu, circle, true, size);
        network.addCurve(curve);
        centres.push_back(x);
      } catch (const InputError&) {
      }
    }
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void BM_DragInNeighbourhoodOf20Circles(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<int> all(20);
  for (int i = 0; i < 20; ++i) all[i] = i;
  NetworkSolver solver(s.embedding, s.network, all);
  const auto start = curvePositions(s.embedding, s.network.curve(0));
  const Eigen::Vector3d n = s.surface.evaluate(s.network.curve(0).points[0]).normal;
  const Eigen::Vector3d side = n.unitOrthogonal();
  int frame = 0;
  for (auto _ : state) {
    // The pointer moves a little every frame, as in a drag.
    const double a = 0.002 * s.surface.scale() * ++frame;
    solver.setPulls({Pull{0, 0.0, start[0] + std::min(a, 0.05 * s.surface.scale()) * side}});
    const StepReport r = solver.step();
    benchmark::DoNotOptimize(r.energy);
  }
  state.counters["dofs"] = solver.dofCount();
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DragInNeighbourhoodOf20Circles)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
