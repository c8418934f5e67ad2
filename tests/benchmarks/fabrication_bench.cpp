// Export for printing: how the solid's error and size follow the voxel size (a torus against
// its closed form), and the whole export of the 100-circle bunny packing at 80 mm with 0.8 mm
// rods (packed once, about 10 s of set-up), by phase: meshing, checks, report.
#include "core/fabrication/capsule_union.h"
#include "core/fabrication/fabrication.h"
#include "core/fabrication/solid_check.h"
#include "core/mesh/mesh_import.h"
#include "core/solver/pack_surface.h"
#include "core/surface/limit_surface.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

using namespace cw::core;
using Eigen::Vector3d;

namespace {

constexpr double kTorusR = 10.0, kTubeR = 1.0;  // mm

std::vector<Capsule> torusCapsules() {
  std::vector<Vector3d> p;
  for (int i = 0; i < 48; ++i) p.push_back(kTorusR * Vector3d(std::cos(i * M_PI / 24), std::sin(i * M_PI / 24), 0));
  std::vector<Capsule> caps;
  appendCurveCapsules({resampleCatmullRom(p, true, kTubeR / 40), true, kTubeR}, 0, caps);
  return caps;
}

/** Argument: voxels per tube radius. Counters: the volume's relative error (%), the largest
 *  distance of a vertex or face centre from the analytic tube (in tube radii), triangles. */
void BM_TorusAtVoxelSize(benchmark::State& state) {
  const auto caps = torusCapsules();
  VoxelMeshOptions o;
  o.voxelSize = kTubeR / static_cast<double>(state.range(0));
  SolidMesh m;
  for (auto _ : state) {
    m = *meshCapsuleUnion(caps, o);
    benchmark::DoNotOptimize(m.triangles.data());
  }
  auto error = [](const Vector3d& x) { return std::abs(std::hypot(std::hypot(x.x(), x.y()) - kTorusR, x.z()) - kTubeR); };
  double worst = 0;
  for (const Vector3d& v : m.vertices) worst = std::max(worst, error(v));
  for (const Eigen::Vector3i& t : m.triangles)
    worst = std::max(worst, error((m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3));
  const double exact = 2 * M_PI * M_PI * kTorusR * kTubeR * kTubeR;
  state.counters["volume_error_pct"] = 100 * (signedVolume(m) - exact) / exact;
  state.counters["max_deviation_r"] = worst / kTubeR;
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}
BENCHMARK(BM_TorusAtVoxelSize)->Arg(3)->Arg(5)->Arg(8)->Arg(10)->Unit(benchmark::kMillisecond);

struct Bunny {
  ControlMesh mesh;
  std::unique_ptr<LimitSurface> limit;
  std::unique_ptr<LimitSurfaceEmbedding> surface;
  Network network{0};
};

const Bunny& packedBunny() {
  static const Bunny b = [] {
    Bunny out;
    out.mesh = importMesh(CURVEWORK_RESOURCES_DIR "/samples/bunny.obj").mesh;
    PackSurfaceOptions o;
    o.curves = 100;
    o.iterations = 1000;
    o.seeding = PackSeeding::FarthestPoint; // as docs/benchmarks.md measured it
    out.network = packSurface(out.mesh, o).network;
    out.limit = std::make_unique<LimitSurface>(out.mesh);
    out.surface = std::make_unique<LimitSurfaceEmbedding>(*out.limit);
    return out;
  }();
  return b;
}

/** The whole export of the packed bunny (the CLI's, without the file): argument voxels per rod
 *  radius (5: the default). */
void BM_ExportPackedBunny(benchmark::State& state) {
  const Bunny& b = packedBunny();
  FabricationOptions o;
  o.modelSizeMm = 80;
  o.rodRadiusMm = 0.4;
  o.voxelMm = 0.4 / static_cast<double>(state.range(0));
  ProjectParameters params;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const auto r = fabricateSolid(b.network, *b.surface, params, o);
    triangles = r->solid.triangleCount();
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_ExportPackedBunny)->Arg(5)->Arg(10)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
