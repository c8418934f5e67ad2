// Packed networks on the Loop limit surface (a sphere, the bunny) as printable solids: closed,
// outward, free of self-intersections, and in as many parts as the tubes touch.
#include "core/fabrication/fabrication.h"
#include "core/fabrication/space_curves.h"
#include "core/mesh/mesh_import.h"
#include "core/project/project.h"
#include "core/solver/pack_sphere.h"
#include "core/solver/pack_surface.h"
#include "tests/test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <numeric>

namespace cw::core {
namespace {

using Eigen::Vector3d;

int root(std::vector<int>& p, int i) {
  while (p[static_cast<std::size_t>(i)] != i) i = p[static_cast<std::size_t>(i)];
  return i;
}

double polylineDistance(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b) {
  double best = INFINITY;  // vertex to segment both ways: enough for polylines this dense
  auto toSegments = [&](const std::vector<Vector3d>& p, const std::vector<Vector3d>& q) {
    for (const Vector3d& x : p)
      for (std::size_t i = 0; i < q.size(); ++i) {
        const Vector3d &s = q[i], &t = q[(i + 1) % q.size()];
        const double u = std::clamp((x - s).dot(t - s) / (t - s).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (x - (s + u * (t - s))).norm());
      }
  };
  toSegments(a, b);
  toSegments(b, a);
  return best;
}

/** Parts of the network by an independent rule: curves whose tubes come within `slack` mm of
 *  touching, or that are connected, belong together. */
int expectedParts(const Network& net, const EmbeddingSurface& surface, double mmPerUnit, double radius, double slack) {
  std::vector<std::vector<Vector3d>> lines;
  for (const EmbeddedCurve& c : net.curves()) {
    std::vector<SurfaceEval> e(c.points.size());
    surface.evaluate(c.points, e);
    std::vector<Vector3d> x;
    for (const SurfaceEval& s : e) x.push_back(mmPerUnit * s.x);
    lines.push_back(resampleCatmullRom(x, true, radius / 40));
  }
  std::vector<int> parent(lines.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const Connection& c : net.connections()) parent[root(parent, c.curveA)] = root(parent, c.curveB);
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (std::size_t j = i + 1; j < lines.size(); ++j)
      if (polylineDistance(lines[i], lines[j]) < 2 * radius + slack)
        parent[root(parent, static_cast<int>(i))] = root(parent, static_cast<int>(j));
  int parts = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) parts += root(parent, static_cast<int>(i)) == static_cast<int>(i);
  return parts;
}

void expectSolidOfNetwork(const Network& net, const EmbeddingSurface& surface, const FabricationOptions& o) {
  ProjectParameters params;
  const auto result = fabricateSolid(net, surface, params, o);
  ASSERT_TRUE(result.has_value());
  const SolidCheck& c = result->check;
  EXPECT_EQ(c.problem(), "");
  EXPECT_TRUE(c.manifold && c.closed && c.outwardOriented && !c.selfIntersecting);
  const PrintabilityReport& r = result->report;
  const double mmPerUnit = r.millimetresPerUnit, radius = r.minRodDiameter / 2;
  // Within two voxels of touching the grid may go either way; beyond that it may not.
  const int most = expectedParts(net, surface, mmPerUnit, radius, -2 * r.voxel);
  const int fewest = expectedParts(net, surface, mmPerUnit, radius, 2 * r.voxel);
  EXPECT_LE(static_cast<int>(r.parts.size()), most);
  EXPECT_GE(static_cast<int>(r.parts.size()), fewest);
  int named = 0;  // every curve is in exactly one part
  for (const SolidPart& p : r.parts) named += static_cast<int>(p.curves.size());
  EXPECT_EQ(named, net.curveCount());
}

TEST(NetworkSolid, APackedSphereIsPrintable) {
  PackSphereOptions o;
  o.curves = 21;
  o.iterations = 300;
  const PackSphereResult packed = packSphere(o);
  const LimitSurface limit(packed.mesh);
  FabricationOptions f;
  f.modelSizeMm = 60;
  expectSolidOfNetwork(packed.network, LimitSurfaceEmbedding(limit), f);
}

TEST(NetworkSolid, APackedBunnyIsPrintable) {
  const ControlMesh bunny = importMesh(test::sampleFile("bunny.obj")).mesh;
  PackSurfaceOptions o;
  o.curves = 30;
  o.iterations = 400;
  o.seeding = PackSeeding::FarthestPoint; // the networks these cases were chosen on
  const PackSurfaceResult packed = packSurface(bunny, o);
  const LimitSurface limit(bunny);
  FabricationOptions f;
  f.modelSizeMm = 60;
  f.rodRadiusMm = 0.4;
  expectSolidOfNetwork(packed.network, LimitSurfaceEmbedding(limit), f);
}

TEST(NetworkSolid, TubesWithinAVoxelOfEachOtherMeshOnTheFirstLattice) {
  // A 13-circle sphere packing where two tubes come within a voxel of each other: the mesher put
  // a cell's two vertices (one per sheet) at the same point, and the faces meeting there failed
  // the self-intersection check on every lattice, projected or not.
  const Project p = loadProject(test::dataFile("regressions/packed-sphere-coincident-sheets.cwk"));
  const LimitSurface limit(p.mesh);
  FabricationOptions f;
  f.modelSizeMm = 60;
  const auto solid = fabricateSolid(p.network, LimitSurfaceEmbedding(limit), p.parameters, f);
  ASSERT_TRUE(solid.has_value());
  EXPECT_EQ(solid->check.problem(), "");
  EXPECT_EQ(solid->report.attempts, 1);
  EXPECT_TRUE(solid->report.projected);
}

TEST(NetworkSolid, ConnectingEveryTouchingPairLeavesOnePartPerGroup) {
  // The packed sphere with every pair of touching circles connected: the contacts become
  // joints, and none of them is reported as a near miss any more.
  PackSphereOptions o;
  o.curves = 13;
  o.iterations = 300;
  PackSphereResult packed = packSphere(o);
  const LimitSurface limit(packed.mesh);
  const LimitSurfaceEmbedding surface(limit);
  FabricationOptions f;
  f.modelSizeMm = 60;
  ProjectParameters params;
  const auto before = fabricateSolid(packed.network, surface, params, f);
  ASSERT_TRUE(before.has_value());
  ASSERT_FALSE(before->report.nearMisses.empty());
  Network connected = packed.network;
  const double mmPerUnit = before->report.millimetresPerUnit;
  for (const NearMiss& m : before->report.nearMisses) {
    if (m.curveA == m.curveB) continue;
    // The near miss's closest points, as rest arc lengths: the curve vertex nearest to each.
    auto restAt = [&](int curve, const Vector3d& x) {
      const EmbeddedCurve& c = connected.curve(curve);
      std::vector<SurfaceEval> e(c.points.size());
      surface.evaluate(c.points, e);
      int best = 0;
      for (int v = 1; v < static_cast<int>(e.size()); ++v)
        if ((mmPerUnit * e[v].x - x).norm() < (mmPerUnit * e[best].x - x).norm()) best = v;
      return c.rest.arcLength[static_cast<std::size_t>(best)];
    };
    connected.addConnection({m.curveA, restAt(m.curveA, m.pointA), m.curveB, restAt(m.curveB, m.pointB)});
  }
  const auto after = fabricateSolid(connected, surface, params, f);
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(after->check.problem(), "");
  // Only the last try leaves the contour unprojected, and then the report says so.
  EXPECT_EQ(after->report.projected, after->report.attempts < 3);
  const bool warned = std::any_of(after->report.warnings.begin(), after->report.warnings.end(),
                                  [](const std::string& w) { return w.find("thinner than designed") != std::string::npos; });
  EXPECT_EQ(warned, !after->report.projected);
  EXPECT_LT(after->report.nearMisses.size(), before->report.nearMisses.size());
  EXPECT_LE(after->report.parts.size(), before->report.parts.size());
}

}  // namespace
}  // namespace cw::core
