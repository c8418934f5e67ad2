// Closest point, ray picking and the limit tessellation they (and the 3D view) are built on.
#include "core/mesh/mesh_validation.h"
#include "core/util/input_error.h"
#include "tests/core/surface_test_support.h"

#include <gtest/gtest.h>
#include <thread>

using namespace cw::core;
using namespace cw::test;

namespace {

/** Keeps random points off the triangle edges, where several SurfacePoints are the same point. */
std::vector<SurfacePoint> interiorPoints(const ControlMesh& m, int count, unsigned seed) {
  std::vector<SurfacePoint> points = randomPoints(m, count, seed);
  for (SurfacePoint& p : points) p.u = 0.02 + 0.96 * p.u, p.v = 0.02 + 0.96 * p.v;
  return points;
}

double distanceBetween(const LimitSurface& s, const SurfacePoint& a, const SurfacePoint& b) {
  return (s.position(a) - s.position(b)).norm();
}

/** A lower bound for any surface point's distance from q: the tessellation's vertices are
 *  surface points, so the closest point can be no farther than the nearest of them. */
double nearestVertexDistance(const LimitTessellation& t, const Eigen::Vector3d& q) {
  return (t.positions.rowwise() - q.transpose()).rowwise().norm().minCoeff();
}

bool isDisk(const std::string& name) { return name == "disk"; }

}  // namespace

// Points on the surface pushed off along the normal (both ways) project back onto themselves.
TEST(ClosestPoint, RecoversSurfacePointsPushedOffAlongTheNormal) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    int tested = 0;
    for (const SurfacePoint& p : interiorPoints(mesh, 200, 31)) {
      const SurfaceEval e = s.evaluate(p);
      if (isDisk(name) && e.x.head<2>().norm() > 0.7) continue;  // stay clear of the rim
      for (const double sign : {1.0, -1.0}) {
        const ClosestPoint c = s.closestPoint(e.x + sign * 1e-3 * s.scale() * e.normal);
        EXPECT_LT(distanceBetween(s, c.point, p), 1e-9 * s.scale()) << "face " << p.face << " u " << p.u << " v " << p.v;
        EXPECT_NEAR(c.distance, 1e-3 * s.scale(), 1e-10 * s.scale());
        EXPECT_LT((c.position - e.x).norm(), 1e-9 * s.scale());
        ++tested;
      }
    }
    EXPECT_GT(tested, 100);
  }
}

// From anywhere: the result is a stationary point (x - q along the normal) and no farther than
// any point of a finer tessellation, so Newton did not stop in a worse local minimum.
TEST(ClosestPoint, IsStationaryAndNoFartherThanAnySampledSurfacePoint) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    const LimitTessellation fine = s.tessellate(4);
    std::mt19937 rng(8);
    std::normal_distribution<double> gauss;
    const Eigen::Vector3d centre = 0.5 * (mesh.vertices.colwise().minCoeff() + mesh.vertices.colwise().maxCoeff()).transpose();
    for (int i = 0; i < 60; ++i) {
      const Eigen::Vector3d q = centre + 0.6 * s.scale() * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
      const ClosestPoint c = s.closestPoint(q);
      EXPECT_LE(c.distance, nearestVertexDistance(fine, q) + 1e-12 * s.scale());
      EXPECT_NEAR(c.distance, (c.position - q).norm(), 1e-12 * s.scale());
      const SurfaceEval e = s.evaluate(c.point);
      const Eigen::Vector3d r = q - e.x;
      const double b[3] = {1 - c.point.u - c.point.v, c.point.u, c.point.v};
      bool onBoundary = false;
      for (int k = 0; k < 3; ++k)
        onBoundary |= b[k] <= 1e-12 && s.adjacency().neighbourFace[c.point.face][(k + 1) % 3] < 0;
      if (!onBoundary) {
        EXPECT_LT((jacobianOf(e).transpose() * r).norm(), 1e-9 * s.scale() * jacobianOf(e).norm());
      } else {
        // On the rim of the disk the tangent along the boundary is stationary.
        static const Eigen::Vector2d along[3] = {{1, -1}, {0, 1}, {1, 0}};
        for (int k = 0; k < 3; ++k)
          if (b[k] <= 1e-12) {
            const Eigen::Vector3d tangent = jacobianOf(e) * along[k];
            EXPECT_LT(std::abs(tangent.normalized().dot(r)), 1e-8 * s.scale());
          }
      }
    }
  }
}

TEST(ClosestPoint, IsSafeToCallFromSeveralThreadsOnAFreshSurface) {
  const LimitSurface s(makeIcosphere(1));
  std::vector<Eigen::Vector3d> queries;
  std::mt19937 rng(2);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 200; ++i) queries.emplace_back(gauss(rng), gauss(rng), gauss(rng));
  std::vector<std::vector<ClosestPoint>> results(4);
  std::vector<std::thread> threads;
  for (auto& out : results)
    threads.emplace_back([&] {
      for (const auto& q : queries) out.push_back(s.closestPoint(q));
    });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < queries.size(); ++i)
    for (const auto& out : results) EXPECT_EQ(out[i].position, results[0][i].position);
}

TEST(ClosestPoint, RejectsNonFiniteQueries) {
  const LimitSurface s(makeIcosphere(1));
  EXPECT_THROW((void)s.closestPoint({std::nan(""), 0, 0}), InputError);
  EXPECT_THROW((void)s.pick({0, 0, INFINITY}, {1, 0, 0}), InputError);
  EXPECT_THROW((void)s.pick({0, 0, 5}, {0, 0, 0}), InputError);
}

// A ray aimed at a surface point from outside along its normal hits that point first on a
// convex surface; on the bunny the first hit is on the ray, on the surface, and no farther.
TEST(RayPick, HitsTheFirstIntersectionOnTheLimitSurface) {
  {
    const LimitSurface s(makeIcosphere(1));
    for (const SurfacePoint& p : interiorPoints(s.controlMesh(), 100, 4)) {
      const SurfaceEval e = s.evaluate(p);
      const auto hit = s.pick(e.x + 3.0 * e.normal, -2.0 * e.normal);
      ASSERT_TRUE(hit.has_value());
      EXPECT_LT(distanceBetween(s, hit->point, p), 1e-10);
      EXPECT_NEAR(hit->t, 1.5, 1e-10);
      EXPECT_GT(hit->normal.dot(e.normal), 1 - 1e-12);
    }
  }
  const LimitSurface s(bunny());
  int occluded = 0;
  for (const SurfacePoint& p : interiorPoints(bunny(), 200, 6)) {
    const SurfaceEval e = s.evaluate(p);
    const Eigen::Vector3d origin = e.x + s.scale() * e.normal, direction = -e.normal;
    const auto hit = s.pick(origin, direction);
    ASSERT_TRUE(hit.has_value());
    EXPECT_LE(hit->t, s.scale() + 1e-9);
    EXPECT_LT((hit->position - (origin + hit->t * direction)).norm(), 1e-10 * s.scale());
    EXPECT_LT((s.position(hit->point) - hit->position).norm(), 1e-12 * s.scale());
    if (distanceBetween(s, hit->point, p) > 1e-9 * s.scale()) ++occluded;
  }
  EXPECT_LT(occluded, 100);  // most points are visible along their own normal
}

TEST(RayPick, MissesWhenTheRayPointsAway) {
  const LimitSurface s(makeIcosphere(1));
  EXPECT_FALSE(s.pick({0, 0, 5}, {0, 0, 1}).has_value());
  EXPECT_FALSE(s.pick({0, 0, 5}, {1, 0, 0}).has_value());
  EXPECT_TRUE(s.pick({0, 0, 5}, {0, 0, -1}).has_value());
}

// The tessellation is a watertight, consistently oriented triangle mesh on the limit surface,
// with one vertex per parameter value of the Loop refinement of the same level.
TEST(LimitTessellation, IsAManifoldMeshOnTheLimitSurface) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    const MeshTopology base = analyzeTopology(mesh);
    for (int level : {0, 1, 3}) {
      SCOPED_TRACE("level " + std::to_string(level));
      const LimitTessellation t = s.tessellate(level);
      const int n = 1 << level;
      EXPECT_EQ(t.segments, n);
      EXPECT_EQ(t.triangles.rows(), static_cast<Eigen::Index>(mesh.faceCount()) * n * n);
      EXPECT_EQ(t.positions.rows(), mesh.vertexCount() + base.edgeCount * (n - 1) + mesh.faceCount() * (n - 1) * (n - 2) / 2);
      ControlMesh asMesh{t.positions, t.triangles};
      EXPECT_NO_THROW(validateControlMesh(asMesh));
      const MeshTopology topo = analyzeTopology(asMesh);
      EXPECT_EQ(topo.eulerCharacteristic, base.eulerCharacteristic);
      EXPECT_EQ(topo.boundaryLoops, base.boundaryLoops);
      for (Eigen::Index v = 0; v < t.positions.rows(); ++v) {
        const SurfaceEval e = s.evaluate(t.params[v]);
        ASSERT_LT((t.positions.row(v).transpose() - e.x).norm(), 1e-15 * s.scale());
        ASSERT_NEAR(t.normals.row(v).norm(), 1.0, 1e-14);
      }
      if (level == 3)  // fine enough for every triangle to face along the limit normals
        for (Eigen::Index f = 0; f < t.triangles.rows(); ++f) {
          const Eigen::Vector3d a = t.positions.row(t.triangles(f, 0)), b = t.positions.row(t.triangles(f, 1)),
                                c = t.positions.row(t.triangles(f, 2));
          const Eigen::Vector3d faceNormal = (b - a).cross(c - a);
          for (int k = 0; k < 3; ++k) ASSERT_GT(faceNormal.dot(t.normals.row(t.triangles(f, k))), 0.0);
        }
    }
    // The vertices are the limits of the Loop-refined vertices of the same level.
    const TrackedRefinement refined = refineTracked(s, 2).back();
    const LimitTessellation t = s.tessellate(2);
    ASSERT_EQ(t.positions.rows(), refined.mesh.vertexCount());
    ASSERT_EQ(t.triangles.rows(), refined.mesh.faceCount());
    for (int v = 0; v < refined.mesh.vertexCount(); ++v) {
      const auto [tri, bary] = t.locate(refined.params[v]);
      int corner = 0;
      ASSERT_NEAR(bary.maxCoeff(&corner), 1.0, 1e-12);
      EXPECT_LT((t.positions.row(t.triangles(tri, corner)).transpose() - s.position(refined.params[v])).norm(),
                1e-12 * s.scale());
    }
  }
}

TEST(LimitTessellation, LocatesSurfacePointsInItsTriangles) {
  const LimitSurface s(bunny());
  const LimitTessellation t = s.tessellate(3);
  for (const SurfacePoint& p : randomPoints(bunny(), 2000, 17)) {
    const auto [tri, bary] = t.locate(p);
    EXPECT_EQ(t.baseFace(tri), p.face);
    EXPECT_GE(bary.minCoeff(), -1e-12);
    EXPECT_NEAR(bary.sum(), 1.0, 1e-12);
    const SurfacePoint back = t.pointIn(tri, bary);
    EXPECT_EQ(back.face, p.face);
    EXPECT_NEAR(back.u, p.u, 1e-14);
    EXPECT_NEAR(back.v, p.v, 1e-14);
    // Linear interpolation of the corners lies within the tessellation's sagitta of the surface.
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) x += bary[k] * t.positions.row(t.triangles(tri, k)).transpose();
    EXPECT_LT((x - s.position(p)).norm(), 0.01 * s.scale());
  }
  EXPECT_THROW((void)s.tessellate(-1), InputError);
  EXPECT_THROW((void)s.tessellate(9), InputError);
}
