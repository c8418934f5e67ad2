// Limit surface speed on the bunny: batched evaluation (position, first and second
// derivatives, normal), tracing, closest point, construction, and OpenSubdiv's Bfr evaluating
// the same points for comparison (see the top of core/surface/limit_surface.cpp).
#include "core/mesh/mesh_import.h"
#include "core/surface/limit_surface.h"

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>
#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include <random>
#include <string>

using namespace cw::core;

namespace {

const ControlMesh& bunny() {
  static const ControlMesh m = importMesh(std::string(CURVEWORK_RESOURCES_DIR) + "/samples/bunny.obj").mesh;
  return m;
}

const LimitSurface& bunnySurface() {
  static const LimitSurface s(bunny());
  return s;
}

std::vector<SurfacePoint> randomPoints(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> face(0, bunny().faceCount() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<SurfacePoint> out;
  for (int i = 0; i < count; ++i) {
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    out.push_back({face(rng), u, v});
  }
  return out;
}

void BM_EvaluateBatch(benchmark::State& state) {
  const LimitSurface& s = bunnySurface();
  const std::vector<SurfacePoint> points = randomPoints(static_cast<int>(state.range(0)), 1);
  std::vector<SurfaceEval> out(points.size());
  for (auto _ : state) {
    s.evaluate(points, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_EvaluateBatch)->Arg(1000)->Arg(100000);

/** Points as the solver sees them: 1000 curves of 100 vertices each, consecutive vertices a
 *  short traced step apart, so neighbouring points share patches. */
void BM_EvaluateBatchAlongCurves(benchmark::State& state) {
  const LimitSurface& s = bunnySurface();
  std::vector<SurfacePoint> points;
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> angle(0.0, 2 * M_PI);
  for (const SurfacePoint& start : randomPoints(1000, 7)) {
    const double a = angle(rng);
    const Eigen::Vector2d step(0.05 * std::cos(a), 0.05 * std::sin(a));
    TraceResult r;
    r.point = start;
    r.direction = step;
    for (int i = 0; i < 100; ++i) {
      points.push_back(r.point);
      r = s.trace(r.point, r.direction);
    }
  }
  std::vector<SurfaceEval> out(points.size());
  for (auto _ : state) {
    s.evaluate(points, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_EvaluateBatchAlongCurves);

void BM_Position(benchmark::State& state) {
  const LimitSurface& s = bunnySurface();
  const std::vector<SurfacePoint> points = randomPoints(100000, 2);
  for (auto _ : state)
    for (const SurfacePoint& p : points) benchmark::DoNotOptimize(s.position(p));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_Position);

/** Tracing steps of a given parametric length in random directions: short ones (a Newton
 *  step, mostly inside one triangle) and long ones crossing several triangles. */
void BM_Trace(benchmark::State& state) {
  const LimitSurface& s = bunnySurface();
  const double length = static_cast<double>(state.range(0)) / 100.0;
  const std::vector<SurfacePoint> starts = randomPoints(10000, 3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> angle(0.0, 2 * M_PI);
  std::vector<Eigen::Vector2d> steps;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const double a = angle(rng);
    steps.emplace_back(length * std::cos(a), length * std::sin(a));
  }
  int64_t crossings = 0;
  for (auto _ : state)
    for (std::size_t i = 0; i < starts.size(); ++i) {
      const TraceResult r = s.trace(starts[i], steps[i]);
      crossings += r.edgeCrossings + r.vertexCrossings;
      benchmark::DoNotOptimize(r.point);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(starts.size()));
  state.counters["crossings_per_step"] =
      static_cast<double>(crossings) / static_cast<double>(state.iterations() * starts.size());
}
BENCHMARK(BM_Trace)->Arg(5)->Arg(300);

void BM_ClosestPoint(benchmark::State& state) {
  const LimitSurface& s = bunnySurface();
  std::vector<Eigen::Vector3d> queries;
  for (const SurfacePoint& p : randomPoints(2000, 5)) {
    const SurfaceEval e = s.evaluate(p);
    queries.push_back(e.x + 0.01 * s.scale() * e.normal);
  }
  (void)s.closestPoint(queries.front());  // builds the AABB tree once, outside the timing
  for (auto _ : state)
    for (const Eigen::Vector3d& q : queries) benchmark::DoNotOptimize(s.closestPoint(q));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(queries.size()));
}
BENCHMARK(BM_ClosestPoint);

void BM_Construct(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(LimitSurface(bunny()));
}
BENCHMARK(BM_Construct)->Unit(benchmark::kMillisecond);

/** The same batched evaluation through OpenSubdiv's Bfr, one prepared Surface per face. */
void BM_BfrEvaluateBatch(benchmark::State& state) {
  namespace Far = OpenSubdiv::Far;
  namespace Bfr = OpenSubdiv::Bfr;
  namespace Sdc = OpenSubdiv::Sdc;
  const ControlMesh& m = bunny();
  const std::vector<int> vertsPerFace(m.faceCount(), 3);
  Far::TopologyDescriptor desc;
  desc.numVertices = m.vertexCount();
  desc.numFaces = m.faceCount();
  desc.numVertsPerFace = vertsPerFace.data();
  desc.vertIndicesPerFace = m.faces.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, sdc)));
  Bfr::RefinerSurfaceFactory<>::Options options;
  options.SetApproxLevelSmooth(6);
  const Bfr::RefinerSurfaceFactory<> factory(*refiner, options);
  std::vector<Bfr::Surface<double>> surfaces(m.faceCount());
  std::vector<std::vector<double>> patchPoints(m.faceCount());
  const Bfr::Surface<double>::PointDescriptor pd(3);
  for (int f = 0; f < m.faceCount(); ++f) {
    factory.InitVertexSurface(f, &surfaces[f]);
    patchPoints[f].resize(3 * surfaces[f].GetNumPatchPoints());
    surfaces[f].PreparePatchPoints(m.vertices.data(), pd, patchPoints[f].data(), pd);
  }
  const std::vector<SurfacePoint> points = randomPoints(static_cast<int>(state.range(0)), 1);
  std::vector<SurfaceEval> out(points.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double uv[2] = {points[i].u, points[i].v};
      SurfaceEval& e = out[i];
      surfaces[points[i].face].Evaluate(uv, patchPoints[points[i].face].data(), pd, e.x.data(), e.xu.data(),
                                        e.xv.data(), e.xuu.data(), e.xuv.data(), e.xvv.data());
      e.normal = e.xu.cross(e.xv).normalized();
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_BfrEvaluateBatch)->Arg(100000);

}  // namespace
