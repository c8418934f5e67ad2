// Heat-method geodesic distances on the limit surface, against exact answers: Euclidean
// distance on a flat mesh, and exact polyhedral shortest paths (CGAL) on the same tessellation.
#include "core/surface/geodesic_distance.h"
#include "core/util/input_error.h"
#include "tests/core/surface_test_support.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <gtest/gtest.h>
#include <thread>

using namespace cw::core;
using namespace cw::test;

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<CGAL::Surface_mesh_shortest_path_traits<Kernel, Mesh>>;

Mesh toCgal(const LimitTessellation& t) {
  Mesh m;
  for (Eigen::Index v = 0; v < t.positions.rows(); ++v)
    m.add_vertex(Kernel::Point_3(t.positions(v, 0), t.positions(v, 1), t.positions(v, 2)));
  for (Eigen::Index f = 0; f < t.triangles.rows(); ++f)
    m.add_face(Mesh::Vertex_index(t.triangles(f, 0)), Mesh::Vertex_index(t.triangles(f, 1)),
               Mesh::Vertex_index(t.triangles(f, 2)));
  return m;
}

/** The tessellation vertex a source snaps to (its nearest corner in parameter space). */
int snapped(const LimitTessellation& t, const SurfacePoint& p) {
  const auto [tri, bary] = t.locate(p);
  int corner = 0;
  bary.maxCoeff(&corner);
  return t.triangles(tri, corner);
}

/** Mean edge length of a tessellation: the heat method is first order in it. */
double meanEdge(const LimitTessellation& t) {
  double sum = 0;
  for (Eigen::Index f = 0; f < t.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) sum += (t.positions.row(t.triangles(f, k)) - t.positions.row(t.triangles(f, (k + 1) % 3))).norm();
  return sum / (3.0 * t.triangles.rows());
}

}  // namespace

// On a flat mesh the geodesic distance is the Euclidean distance.
TEST(GeodesicDistance, IsEuclideanOnAFlatMesh) {
  const LimitSurface s(makeDiskPatch(8, 0.0));
  const GeodesicDistance g(s, 3);
  const LimitTessellation& t = g.tessellation();
  const int source = snapped(t, s.closestPoint(Eigen::Vector3d::Zero()).point);
  const SurfacePoint sourcePoint = t.params[source];
  const Eigen::Vector3d centre = s.position(sourcePoint);
  const std::vector<double>& d = *g.vertexDistances(std::span(&sourcePoint, 1));
  EXPECT_EQ(d[source], 0.0);
  double worst = 0;
  int compared = 0;
  for (Eigen::Index v = 0; v < t.positions.rows(); ++v) {
    const double exact = (t.positions.row(v).transpose() - centre).norm();
    if (t.positions.row(v).head<2>().norm() > 0.7 || exact < 0.1) continue;  // clear of the rim and source
    worst = std::max(worst, std::abs(d[v] - exact) / exact);
    ++compared;
  }
  EXPECT_GT(compared, 1000);
  EXPECT_LT(worst, 0.03);
  std::printf("flat disk: worst relative error %.3f (mean edge %.4f)\n", worst, meanEdge(t));
}

namespace {

struct Errors {
  double mean = 0, worst = 0, edge = 0;  // absolute errors, and the mean edge length
};

/** Heat-method distances from one source against exact polyhedral geodesics on the same
 *  tessellation (CGAL's Surface_mesh_shortest_path). */
Errors againstExact(const LimitSurface& s, int level, const SurfacePoint& source) {
  const GeodesicDistance g(s, level);
  const LimitTessellation& t = g.tessellation();
  const Mesh cgal = toCgal(t);
  ShortestPath exact(cgal);
  exact.add_source_point(Mesh::Vertex_index(snapped(t, source)));
  const std::vector<double>& d = *g.vertexDistances(std::span(&source, 1));
  Errors e;
  e.edge = meanEdge(t);
  const Eigen::Index step = std::max<Eigen::Index>(1, t.positions.rows() / 3000);
  int compared = 0;
  for (Eigen::Index v = 0; v < t.positions.rows(); v += step) {
    const double err = std::abs(d[v] - exact.shortest_distance_to_source_points(Mesh::Vertex_index(v)).first);
    e.worst = std::max(e.worst, err);
    e.mean += err;
    ++compared;
  }
  e.mean /= compared;
  return e;
}

}  // namespace

// Against exact polyhedral geodesics on the same tessellation: the heat method is first order
// in the edge length h, so the error is a small multiple of h and shrinks when h halves.
TEST(GeodesicDistance, MatchesExactPolyhedralShortestPathsToFirstOrder) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    const SurfacePoint source{mesh.faceCount() / 3, 0.2, 0.3};
    const bool big = mesh.faceCount() > 1000;  // the exact reference is slow on the bunny
    const Errors coarse = againstExact(s, big ? 1 : 2, source);
    EXPECT_LT(coarse.mean, coarse.edge);
    EXPECT_LT(coarse.worst, 3 * coarse.edge);
    std::printf("%-10s heat vs exact polyhedral: mean %.4f worst %.4f (edge %.4f)", name.c_str(), coarse.mean,
                coarse.worst, coarse.edge);
    if (!big) {
      const Errors fine = againstExact(s, 3, source);
      EXPECT_LT(fine.mean, 0.75 * coarse.mean);
      EXPECT_LT(fine.mean, fine.edge);
      std::printf("; one level finer: mean %.4f worst %.4f (edge %.4f)", fine.mean, fine.worst, fine.edge);
    }
    std::printf("\n");
  }
}

TEST(GeodesicDistance, TargetsInterpolateAndSeveralSourcesTakeTheNearest) {
  const LimitSurface s(bunny());
  const GeodesicDistance g(s, 2);
  const SurfacePoint a{100, 0.3, 0.3}, b{2500, 0.1, 0.6};
  const std::vector<SurfacePoint> targets = randomPoints(bunny(), 300, 4);
  const std::vector<double> da = g.distances(std::span(&a, 1), targets), db = g.distances(std::span(&b, 1), targets);
  const std::vector<SurfacePoint> both{a, b};
  const std::vector<double> dab = g.distances(both, targets);
  const double edge = meanEdge(g.tessellation());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    EXPECT_NEAR(dab[i], std::min(da[i], db[i]), 2 * edge + 0.03 * std::min(da[i], db[i]));
    EXPECT_GE(da[i], 0.0);
    // A target's distance lies between its tessellation triangle's corner distances.
    const auto [tri, bary] = g.tessellation().locate(targets[i]);
    const std::vector<double>& field = *g.vertexDistances(std::span(&a, 1));
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < 3; ++k) lo = std::min(lo, field[g.tessellation().triangles(tri, k)]), hi = std::max(hi, field[g.tessellation().triangles(tri, k)]);
    EXPECT_GE(da[i], lo - 1e-12);
    EXPECT_LE(da[i], hi + 1e-12);
  }
  // Roughly symmetric: the heat method is not exactly, but to first order.
  EXPECT_NEAR(g.distance(std::span(&a, 1), b), g.distance(std::span(&b, 1), a), 3 * edge);
  // Sources snap to their nearest tessellation vertex, so a source's own distance is below
  // one edge.
  EXPECT_LT(g.distance(std::span(&a, 1), a), edge);
}

// One solve per source set: repeats, reorderings and duplicates hit the cache.
TEST(GeodesicDistance, CachesOneSolvePerSourceSet) {
  const LimitSurface s(makeIcosphere(1));
  const GeodesicDistance g(s, 2);
  const std::vector<SurfacePoint> set{{3, 0.2, 0.2}, {40, 0.5, 0.1}};
  const std::vector<SurfacePoint> reordered{{40, 0.5, 0.1}, {3, 0.2, 0.2}, {3, 0.2, 0.2}};
  const auto first = g.vertexDistances(set);
  EXPECT_EQ(g.solveCount(), 1);
  EXPECT_EQ(g.vertexDistances(set).get(), first.get());
  EXPECT_EQ(g.vertexDistances(reordered).get(), first.get());
  EXPECT_EQ(g.solveCount(), 1);
  (void)g.distances(set, std::vector<SurfacePoint>{{7, 0.1, 0.1}});
  EXPECT_EQ(g.solveCount(), 1);
  const SurfacePoint other{9, 0.3, 0.3};
  (void)g.vertexDistances(std::span(&other, 1));
  EXPECT_EQ(g.solveCount(), 2);
  // Beyond the capacity the least recently used set is dropped and solved again when asked.
  for (int f = 0; f < static_cast<int>(GeodesicDistance::kCacheCapacity) + 1; ++f) {
    const SurfacePoint p{f, 0.3, 0.3};
    (void)g.vertexDistances(std::span(&p, 1));
  }
  const int before = g.solveCount();
  EXPECT_EQ(*g.vertexDistances(set), *first);  // recomputed, same numbers
  EXPECT_EQ(g.solveCount(), before + 1);
}

TEST(GeodesicDistance, IsSafeToQueryFromSeveralThreads) {
  const LimitSurface s(makeTorus(1.0, 0.35, 16, 8));
  const GeodesicDistance g(s, 2);
  const std::vector<SurfacePoint> targets = randomPoints(s.controlMesh(), 50, 1);
  std::vector<std::vector<double>> results(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < results.size(); ++i)
    threads.emplace_back([&, i] {
      for (int f = 0; f < 8; ++f) {
        const SurfacePoint source{f * 20, 0.25, 0.25};
        const std::vector<double> d = g.distances(std::span(&source, 1), targets);
        results[i].insert(results[i].end(), d.begin(), d.end());
      }
    });
  for (auto& t : threads) t.join();
  for (const auto& r : results) EXPECT_EQ(r, results[0]);
  EXPECT_EQ(g.solveCount(), 8);
}

TEST(GeodesicDistance, RejectsBadSources) {
  const LimitSurface s(makeIcosphere(1));
  const GeodesicDistance g(s, 1);
  EXPECT_THROW((void)g.vertexDistances({}), InputError);
  const SurfacePoint bad{-1, 0.1, 0.1}, outside{0, 0.9, 0.9};
  EXPECT_THROW((void)g.vertexDistances(std::span(&bad, 1)), InputError);
  EXPECT_THROW((void)g.distance(std::span(&outside, 1), {0, 0.1, 0.1}), InputError);
  const SurfacePoint ok{0, 0.1, 0.1};
  EXPECT_THROW((void)g.distance(std::span(&ok, 1), bad), InputError);
  EXPECT_THROW(GeodesicDistance(s, 9), InputError);
}
