// Structural analysis speed on a network of about 100 curves: small circles at Fibonacci points
// of a 50 mm sphere, large enough that neighbours overlap, fused where they touch (the shape of
// a circle packing). Model building (with contact fusing), the eigenanalysis (20 modes), the
// virtual edges, the whole stability analysis, and probing loads. Also the eigenanalysis of the
// 83-circle pack-sphere result (section 6.1, grown by the network solver; set-up ~20 s) and of
// 100 circles packed on the bunny until they touch (section 4.3; set-up ~30 s).
#include "core/analysis/network_analysis.h"
#include "core/analysis/network_to_rods.h"
#include "core/analysis/probe.h"
#include "core/analysis/rod_energy.h"
#include "core/analysis/rod_statics.h"
#include "core/analysis/stability_analysis.h"
#include "core/mesh/mesh_import.h"
#include "core/project/project.h"
#include "core/solver/pack_sphere.h"
#include "core/solver/pack_surface.h"
#include "core/surface/geodesic_distance.h"

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

using namespace cw::core;

namespace {

constexpr double kSphere = 50.0;  // mm
constexpr int kBunnyIterations = 1000;

RodNetworkInput circlesOnSphere(int count) {
  RodNetworkInput in;
  in.rodRadius = 0.5;
  // Angular radius: 0.56 of the hexagonal spacing of `count` points, so neighbours cross.
  const double spacing = std::sqrt(8.0 * M_PI / (std::sqrt(3.0) * count));
  const double alpha = 0.56 * spacing;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count, r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d c(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const Eigen::Vector3d u = c.unitOrthogonal(), v = c.cross(u);
    Polyline3 p;
    p.closed = true;
    for (int k = 0; k < 96; ++k) {
      const double a = 2.0 * M_PI * k / 96;
      const Eigen::Vector3d d = std::cos(alpha) * c + std::sin(alpha) * (std::cos(a) * u + std::sin(a) * v);
      p.points.push_back(kSphere * d);
      p.normals.push_back(d);
    }
    in.curves.push_back(std::move(p));
  }
  return in;
}

const RodNetworkInput& network() {
  static const RodNetworkInput in = circlesOnSphere(100);
  return in;
}

const RodModel& model() {
  static const RodModel m = RodModel::build(network());
  return m;
}

void BM_BuildRodModel(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(RodModel::build(network()));
  const RodModel& m = model();
  state.counters["curves"] = static_cast<double>(m.curves().size());
  state.counters["components"] = static_cast<double>(m.components().size());
  state.counters["junctions"] = static_cast<double>(m.junctions().size());
}
BENCHMARK(BM_BuildRodModel)->Unit(benchmark::kMillisecond);

void BM_Modes20(benchmark::State& state) {
  const RodModel& m = model();
  std::optional<ModalAnalysis> r;
  for (auto _ : state) r = computeModes(m);
  state.counters["dofs"] = m.dofCount();
  state.counters["nodes"] = static_cast<double>(m.nodes().size());
  state.counters["bodies"] = static_cast<double>(m.bodies().size());
  state.counters["operations"] = r->operations;
  state.counters["lambda0"] = r->eigenvalues[0];
}
BENCHMARK(BM_Modes20)->Unit(benchmark::kMillisecond);

void BM_VirtualEdges(benchmark::State& state) {
  const RodModel& m = model();
  VirtualEdgeOptions o;
  o.radius = 8.0;
  std::optional<std::vector<VirtualEdge>> e;
  for (auto _ : state) e = findVirtualEdges(m, o, sphereDistances(Eigen::Vector3d::Zero(), kSphere));
  state.counters["edges"] = static_cast<double>(e->size());
}
BENCHMARK(BM_VirtualEdges)->Unit(benchmark::kMillisecond);

void BM_StabilityAnalysis(benchmark::State& state) {
  StabilityOptions o;
  o.virtualEdges.radius = 8.0;
  for (auto _ : state)
    benchmark::DoNotOptimize(analyzeStability(network(), o, sphereDistances(Eigen::Vector3d::Zero(), kSphere)));
}
BENCHMARK(BM_StabilityAnalysis)->Unit(benchmark::kMillisecond);

const std::vector<VirtualEdge>& probeEdges() {
  static const std::vector<VirtualEdge> edges = [] {
    VirtualEdgeOptions vo;
    vo.radius = 8.0;
    return *findVirtualEdges(model(), vo, sphereDistances(Eigen::Vector3d::Zero(), kSphere));
  }();
  return edges;
}

/** Probing at 0.1 N on one thread, per load case (the CLI default runs 1000 of them). */
void BM_ProbeLoads(benchmark::State& state) {
  const RodModel& m = model();
  const std::vector<VirtualEdge>& edges = probeEdges();
  ProbeOptions o;
  o.loadCount = static_cast<int>(state.range(0));
  o.threads = 1;
  std::optional<ProbeResult> r;
  for (auto _ : state) r = probeNetwork(m, edges, o);
  int iterations = 0;
  for (const ProbeSample& s : r->samples) iterations += s.iterations;
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["newton_per_load"] = static_cast<double>(iterations) / state.range(0);
  state.counters["unconverged"] = r->unconverged;
  state.counters["average_peak"] = r->averagePeak;
}
BENCHMARK(BM_ProbeLoads)->Arg(10)->Unit(benchmark::kMillisecond);

/** Probing at 0.1 N: 50 load cases on 1 and on 2 threads (wall time; CPU time of all threads). */
void BM_ProbeLoadsThreads(benchmark::State& state) {
  const RodModel& m = model();
  const std::vector<VirtualEdge>& edges = probeEdges();
  ProbeOptions o;
  o.loadCount = static_cast<int>(state.range(0));
  o.threads = static_cast<int>(state.range(1));
  std::optional<ProbeResult> r;
  for (auto _ : state) r = probeNetwork(m, edges, o);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["unconverged"] = r->unconverged;
  state.counters["average_peak"] = r->averagePeak;
}
BENCHMARK(BM_ProbeLoadsThreads)
    ->ArgNames({"loads", "threads"})
    ->Args({50, 1})
    ->Args({50, 2})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/** The 83-circle packing of Table 1 after 500 solver steps, scaled to a sphere of about 50 mm
 *  radius (the Loop limit of the unit icosphere has radius ~0.7), its contacts fused. */
const RodModel& packSphereModel() {
  static const RodModel m = [] {
    PackSphereOptions o;
    o.curves = 83;
    o.iterations = 500;
    const PackSphereResult r = packSphere(o);
    const LimitSurface surface(r.mesh);
    const LimitSurfaceEmbedding embedding(surface);
    NetworkRodOptions no;
    no.millimetresPerUnit = 70.0;
    return RodModel::build(networkToRods(r.network, embedding, no).input);
  }();
  return m;
}

void BM_Modes20_PackSphere83(benchmark::State& state) {
  const RodModel& m = packSphereModel();
  std::optional<ModalAnalysis> r;
  for (auto _ : state) r = computeModes(m);
  state.counters["dofs"] = m.dofCount();
  state.counters["curves"] = static_cast<double>(m.curves().size());
  state.counters["components"] = static_cast<double>(m.components().size());
  state.counters["fused"] = static_cast<double>(m.junctions().size());
}
BENCHMARK(BM_Modes20_PackSphere83)->Unit(benchmark::kMillisecond);

/** A state of the pack-sphere model as a probing load case meets it: the linear response to
 *  0.1 N at a node, held at the default supports. */
const RodState& loadedPackSphereState() {
  static const RodState s = [] {
    const RodModel& m = packSphereModel();
    const StaticSolver solver(m, defaultSupports(m));
    const int node = probeLocations(m, solver.supports(), 1, Eigen::Vector3d::UnitZ()).front();
    const std::vector<NodalLoad> loads{{node, Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d::Zero()}};
    return applyIncrement(m, restState(m), solver.linearResponse(loads));
  }();
  return s;
}

/** The exact tangent stiffness of the whole model (probing factorises one per load case). */
void BM_RodHessian_PackSphere83(benchmark::State& state) {
  const RodModel& m = packSphereModel();
  const RodState& s = loadedPackSphereState();
  Eigen::VectorXd g;
  Eigen::SparseMatrix<double> h;
  for (auto _ : state) benchmark::DoNotOptimize(rodEnergy(m, s, {}, &g, &h));
  state.counters["dofs"] = m.dofCount();
}
BENCHMARK(BM_RodHessian_PackSphere83)->Unit(benchmark::kMillisecond);

/** The Gauss-Newton tangent of the whole model (probing's quasi-Newton starts from one). */
void BM_RodGaussNewtonHessian_PackSphere83(benchmark::State& state) {
  const RodModel& m = packSphereModel();
  const RodState& s = loadedPackSphereState();
  Eigen::SparseMatrix<double> h;
  for (auto _ : state) rodGaussNewtonHessian(m, s, {}, h);
}
BENCHMARK(BM_RodGaussNewtonHessian_PackSphere83)->Unit(benchmark::kMillisecond);

/** The energy gradient of the whole model (probing takes about a dozen per load case). */
void BM_RodGradient_PackSphere83(benchmark::State& state) {
  const RodModel& m = packSphereModel();
  const RodState& s = loadedPackSphereState();
  Eigen::VectorXd g;
  for (auto _ : state) benchmark::DoNotOptimize(rodEnergy(m, s, {}, &g));
}
BENCHMARK(BM_RodGradient_PackSphere83)->Unit(benchmark::kMillisecond);

/** 100 circles packed on the bunny (curvework-cli pack's defaults) for enough solver steps that
 *  they touch, at the project's default size (100 mm bounding-box diagonal), contacts fused.
 *  The circles on the two ears and two more stay apart from the rest: five components, the
 *  largest (the one analysed) holds 90 curves. */
struct PackedBunny {
  ControlMesh mesh;
  std::unique_ptr<LimitSurface> surface;
  std::unique_ptr<LimitSurfaceEmbedding> embedding;
  NetworkRods rods;
  std::unique_ptr<RodModel> model;
  Network network{0};
};

const PackedBunny& packedBunny() {
  static const PackedBunny b = [] {
    PackedBunny out;
    out.mesh = importMesh(std::string(CURVEWORK_RESOURCES_DIR) + "/samples/bunny.obj").mesh;
    PackSurfaceOptions o;
    o.curves = 100;
    o.iterations = kBunnyIterations;
    o.seeding = PackSeeding::FarthestPoint; // as docs/benchmarks.md measured it
    const PackSurfaceResult r = packSurface(out.mesh, o);
    out.network = r.network;
    out.surface = std::make_unique<LimitSurface>(out.mesh);
    out.embedding = std::make_unique<LimitSurfaceEmbedding>(*out.surface);
    NetworkRodOptions no;
    no.millimetresPerUnit = ProjectParameters{}.modelSizeMm / out.surface->scale();
    out.rods = networkToRods(r.network, *out.embedding, no);
    out.model = std::make_unique<RodModel>(RodModel::build(out.rods.input));
    return out;
  }();
  return b;
}

const RodModel& packBunnyModel() { return *packedBunny().model; }

/** Virtual edges of the packed bunny at the GUI's default search radius (5 mm, 5% of the
 *  printed size) with heat-method geodesics on the level-2 limit tessellation, as the Analysis
 *  dock runs them (the geodesic set-up included), on 1 and on 2 threads. */
void BM_VirtualEdgesHeat_PackBunny100(benchmark::State& state) {
  const PackedBunny& b = packedBunny();
  VirtualEdgeOptions o;
  o.radius = 5.0;
  std::optional<std::vector<VirtualEdge>> edges;
  int solves = 0;
  for (auto _ : state) {
    const GeodesicDistance heat(*b.surface, 2);
    edges = findVirtualEdges(*b.model, o, surfaceGeodesics(b.rods, heat, static_cast<int>(state.range(0))));
    solves = heat.solveCount();
  }
  state.counters["edges"] = static_cast<double>(edges->size());
  state.counters["heat_solves"] = solves;
  state.counters["nodes"] = static_cast<double>(b.model->nodes().size());
}
BENCHMARK(BM_VirtualEdgesHeat_PackBunny100)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/** The same with the default geodesics: the same heat method, the sources solved in blocks
 *  (HeatGeodesics; set-up included). */
void BM_VirtualEdgesBlockedHeat_PackBunny100(benchmark::State& state) {
  const PackedBunny& b = packedBunny();
  VirtualEdgeOptions o;
  o.radius = 5.0;
  std::optional<std::vector<VirtualEdge>> edges;
  for (auto _ : state) {
    const HeatGeodesics heat(*b.surface, 2);
    edges = findVirtualEdges(*b.model, o, surfaceGeodesics(b.rods, heat, static_cast<int>(state.range(0))));
  }
  state.counters["edges"] = static_cast<double>(edges->size());
}
BENCHMARK(BM_VirtualEdgesBlockedHeat_PackBunny100)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/** HeatGeodesics' set-up alone: tessellation, intrinsic Delaunay flips, two factorisations. */
void BM_HeatGeodesicsSetup_Bunny(benchmark::State& state) {
  const PackedBunny& b = packedBunny();
  for (auto _ : state) {
    const HeatGeodesics heat(*b.surface, 2);
    benchmark::DoNotOptimize(heat.timeStep());
  }
}
BENCHMARK(BM_HeatGeodesicsSetup_Bunny)->Unit(benchmark::kMillisecond);

void BM_Modes20_PackBunny100(benchmark::State& state) {
  const RodModel& m = packBunnyModel();
  std::optional<ModalAnalysis> r;
  for (auto _ : state) r = computeModes(m);
  std::size_t curves = 0;  // in all components; the model holds the largest
  for (const RodComponent& c : m.components()) curves += c.curves.size();
  state.counters["dofs"] = m.dofCount();
  state.counters["curves"] = static_cast<double>(curves);
  state.counters["components"] = static_cast<double>(m.components().size());
  state.counters["analysed_curves"] = static_cast<double>(m.curves().size());
  state.counters["fused"] = static_cast<double>(m.junctions().size());
}
BENCHMARK(BM_Modes20_PackBunny100)->Unit(benchmark::kMillisecond);

/** What the designer waits for after Run in the Analysis dock: the whole analysis of the packed
 *  bunny on its built surface (rods, geodesics, model, 20 modes, virtual edges, scores, weak
 *  spots) at the dock's defaults for a 100 mm print, on every hardware thread. */
void BM_AnalyzeNetwork_PackBunny100(benchmark::State& state) {
  const PackedBunny& b = packedBunny();
  const ProjectParameters parameters;
  NetworkAnalysisSetup setup;
  setup.rods.millimetresPerUnit = millimetresPerUnit(parameters.modelSizeMm, *b.surface);
  setup.rods.rodRadius = b.network.parameters().rodRadius * setup.rods.millimetresPerUnit;  // the packing's
  setup.searchRadiusMm = defaultAnalysisParameters(parameters.modelSizeMm, setup.rods.rodRadius).searchRadiusMm;
  std::optional<StabilityReport> report;
  for (auto _ : state) {
    const PreparedNetwork prepared(b.network, *b.surface, setup);
    report = analyzeNetwork(prepared, ModalOptions{}, StabilityOptions{}.weakSpotCount);
  }
  state.counters["virtual_edges"] = static_cast<double>(report->virtualEdges.size());
  state.counters["analysed_curves"] = static_cast<double>(report->model->curves().size());
}
BENCHMARK(BM_AnalyzeNetwork_PackBunny100)->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
