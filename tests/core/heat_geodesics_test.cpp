// The heat method solved in blocks of sources against CGAL's, one source at a time, and the
// intrinsic Delaunay triangulation it is built on.
#include "core/surface/geodesic_distance.h"
#include "core/solver/supernodal_cholesky.h"
#include "core/surface/heat_geodesics.h"
#include <thread>
#include "core/util/input_error.h"
#include "tests/core/surface_test_support.h"

#include <gtest/gtest.h>
#include <cmath>
#include <numbers>
#include <random>

using namespace cw::core;
using namespace cw::test;

namespace {

/** Every angle sum at the vertices and the total area: an intrinsic flip changes neither. */
struct Intrinsics {
  std::vector<double> angleSum;
  double area = 0;
};
Intrinsics intrinsicsOf(const IntrinsicTriangulation& m) {
  Intrinsics out;
  out.angleSum.assign(static_cast<std::size_t>(m.vertexCount), 0.0);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const PlanarTriangle t = layOut(m.lengths[f]);
    out.area += t.area;
    for (int k = 0; k < 3; ++k) out.angleSum[static_cast<std::size_t>(m.triangles[f][k])] += std::atan2(1.0, t.cot[k]);
  }
  return out;
}

/** The original tessellation as an intrinsic triangulation (no flips). */
IntrinsicTriangulation unflipped(const LimitTessellation& t) {
  IntrinsicTriangulation m;
  m.vertexCount = static_cast<int>(t.positions.rows());
  for (Eigen::Index f = 0; f < t.triangles.rows(); ++f) {
    m.triangles.push_back({t.triangles(f, 0), t.triangles(f, 1), t.triangles(f, 2)});
    std::array<double, 3> l{};
    for (int k = 0; k < 3; ++k) l[k] = (t.positions.row(t.triangles(f, k)) - t.positions.row(t.triangles(f, (k + 1) % 3))).norm();
    m.lengths.push_back(l);
  }
  return m;
}

/** Sources at random surface points, each with the random points within `radius` (straight
 *  line) as its targets: the shape of the virtual-edge search. */
struct Batch {
  std::vector<SurfacePoint> sources;
  std::vector<std::vector<SurfacePoint>> targets;
};
Batch searchBatch(const LimitSurface& s, const ControlMesh& mesh, int sources, int candidates, double radius) {
  Batch b;
  const std::vector<SurfacePoint> from = randomPoints(mesh, sources, 11), to = randomPoints(mesh, candidates, 12);
  for (const SurfacePoint& p : from) {
    std::vector<SurfacePoint> near;
    for (const SurfacePoint& q : to)
      if ((s.position(q) - s.position(p)).norm() < radius) near.push_back(q);
    if (near.empty()) continue;
    b.sources.push_back(p);
    b.targets.push_back(std::move(near));
  }
  return b;
}

double modelSize(const ControlMesh& m) {
  return (m.vertices.colwise().maxCoeff() - m.vertices.colwise().minCoeff()).norm();
}

}  // namespace

TEST(IntrinsicDelaunay, FlipsTheBunnyUntilEveryCotangentWeightIsNonNegative) {
  const LimitSurface s(bunny());
  const LimitTessellation t = s.tessellate(2);
  const IntrinsicTriangulation m = intrinsicDelaunay(t);
  EXPECT_GT(m.flips, 100);  // the limit tessellation is far from Delaunay near irregular vertices
  int negative = 0;
  for (std::size_t h = 0; h < m.twin.size(); ++h) {
    const int g = m.twin[h];
    ASSERT_GE(g, 0);  // closed
    EXPECT_EQ(m.twin[static_cast<std::size_t>(g)], static_cast<int>(h));
    const double w = layOut(m.lengths[h / 3]).cot[(h % 3 + 2) % 3] + layOut(m.lengths[static_cast<std::size_t>(g) / 3]).cot[(g % 3 + 2) % 3];
    negative += w < -1e-12;
    EXPECT_DOUBLE_EQ(m.lengths[h / 3][h % 3], m.lengths[static_cast<std::size_t>(g) / 3][g % 3]);
  }
  EXPECT_EQ(negative, 0);
  // Intrinsic flips keep the surface: the same angle sum at every vertex, the same area.
  const Intrinsics before = intrinsicsOf(unflipped(t)), after = intrinsicsOf(m);
  EXPECT_NEAR(after.area, before.area, 1e-9 * before.area);
  double worst = 0;
  for (std::size_t v = 0; v < before.angleSum.size(); ++v) worst = std::max(worst, std::abs(after.angleSum[v] - before.angleSum[v]));
  EXPECT_LT(worst, 1e-9);
}

TEST(IntrinsicDelaunay, RefusesANonManifoldTessellation) {
  LimitTessellation t;
  t.positions = VertexMatrix(4, 3);
  t.positions << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  t.triangles = FaceMatrix(2, 3);
  t.triangles << 0, 1, 2, 0, 1, 3;  // both use 0->1
  EXPECT_THROW(intrinsicDelaunay(t), InputError);
}

// The systems are CGAL's: the same distances to rounding, one source or a block of them.
TEST(HeatSystem, GivesCgalsHeatMethodDistances) {
  const LimitSurface s(bunny());
  const GeodesicDistance cgal(s, 2);
  const IntrinsicTriangulation m = intrinsicDelaunay(cgal.tessellation());
  std::vector<int> faces(m.triangles.size());
  for (std::size_t f = 0; f < faces.size(); ++f) faces[f] = static_cast<int>(f);
  const std::vector<HeatPiece> whole = HeatSystem::pieces(m, faces, {0});
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(static_cast<int>(whole.front().vertices.size()), m.vertexCount);
  const HeatSystem system(m, m.meanEdgeLength * m.meanEdgeLength, whole.front());
  const std::vector<int> sources{0, 777, 20000};
  const HeatSystem::RowMajorMatrix phi = system.potentials(sources);
  for (std::size_t j = 0; j < sources.size(); ++j) {
    const SurfacePoint p = cgal.tessellation().params[static_cast<std::size_t>(sources[j])];
    const std::vector<double>& reference = *cgal.vertexDistances(std::span(&p, 1));
    const std::vector<double> alone = system.distances(sources[j]);
    double worst = 0, largest = 0, blockVsAlone = 0;
    for (std::size_t v = 0; v < alone.size(); ++v) {
      worst = std::max(worst, std::abs(alone[v] - reference[v]));
      largest = std::max(largest, reference[v]);
      const double inBlock = HeatSystem::distance(phi(static_cast<Eigen::Index>(v), static_cast<Eigen::Index>(j)),
                                                  phi(sources[j], static_cast<Eigen::Index>(j)));
      blockVsAlone = std::max(blockVsAlone, std::abs(inBlock - alone[v]));
    }
    EXPECT_LT(worst, 1e-6 * largest) << "source " << sources[j];
    EXPECT_LT(blockVsAlone, 1e-9 * largest) << "source " << sources[j];
  }
}

// A block of right-hand sides through the supernodal factor: each column as solved alone.
TEST(SupernodalCholesky, SolvesABlockOfRightHandSidesAsEachAlone) {
  const int n = 400;
  std::vector<Eigen::Triplet<double>> t;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 8.0);
    for (int d : {1, 7, 20})
      if (i + d < n) t.emplace_back(i + d, i, u(rng));
  }
  Eigen::SparseMatrix<double> lower(n, n);
  lower.setFromTriplets(t.begin(), t.end());
  lower.makeCompressed();
  SupernodalCholesky chol;
  chol.analyze(lower);
  ASSERT_TRUE(chol.factorize(lower.valuePtr()));
  SupernodalCholesky::RowMajorMatrix b(n, 5);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = u(rng);
  SupernodalCholesky::RowMajorMatrix x = b;
  chol.solveInPlace(x);
  const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
  for (int j = 0; j < 5; ++j) {
    const Eigen::VectorXd alone = chol.solve(b.col(j));
    EXPECT_LT((x.col(j) - alone).norm(), 1e-12 * alone.norm());
    EXPECT_LT((full * x.col(j) - b.col(j)).norm(), 1e-10 * b.col(j).norm());
  }
}

// The default geodesics: every source's distances as CGAL's heat method gives them, within 1%
// (so the same virtual-edge scores within 1%); in fact to rounding.
TEST(HeatGeodesics, MatchCgalsHeatMethodWithinOnePercent) {
  const LimitSurface s(bunny());
  const GeodesicDistance global(s, 2);
  const HeatGeodesics blocked(s, 2);
  const Batch b = searchBatch(s, bunny(), 150, 4000, 0.05 * modelSize(bunny()));
  ASSERT_GT(b.sources.size(), 100u);
  const auto reference = global.distancesFromEach(b.sources, b.targets, 2);
  const auto d = blocked.distancesFromEach(b.sources, b.targets, 2);
  ASSERT_EQ(d.size(), reference.size());
  double worst = 0;
  int compared = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    ASSERT_EQ(d[i].size(), reference[i].size());
    for (std::size_t k = 0; k < d[i].size(); ++k) {
      worst = std::max(worst, std::abs(d[i][k] - reference[i][k]) / reference[i][k]);
      ++compared;
    }
  }
  std::printf("%d distances from %zu sources, worst relative difference %.2e\n", compared, b.sources.size(), worst);
  EXPECT_GT(compared, 1000);
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(worst, 1e-6);  // the same method: only rounding differs
}

// The split into blocks is fixed by the sources, so any thread count gives the same bits.
TEST(HeatGeodesics, AnyThreadCountGivesTheSameBits) {
  const LimitSurface s(bunny());
  const HeatGeodesics g(s, 1);
  const Batch b = searchBatch(s, bunny(), 3 * HeatGeodesics::kBlock + 5, 2000, 0.08 * modelSize(bunny()));
  const auto one = g.distancesFromEach(b.sources, b.targets, 1);
  for (int threads : {2, 3, 4, 8}) EXPECT_EQ(g.distancesFromEach(b.sources, b.targets, threads), one) << threads;
}

TEST(HeatGeodesics, CancelsAndRefusesBadRequests) {
  const LimitSurface s(bunny());
  const HeatGeodesics g(s, 1);
  const Batch b = searchBatch(s, bunny(), 3 * HeatGeodesics::kBlock, 2000, 0.08 * modelSize(bunny()));
  int calls = 0;
  EXPECT_TRUE(g.distancesFromEach(b.sources, b.targets, 1, [&](double) { return ++calls < 2; }).empty());
  EXPECT_EQ(calls, 2);  // stopped at the second block
  EXPECT_THROW(g.distancesFromEach(b.sources, b.targets, 0), InputError);
  EXPECT_THROW(g.distancesFromEach(b.sources, {}, 1), InputError);
  const std::vector<SurfacePoint> bad{{0, 2.0, 0.0}};
  EXPECT_THROW(g.distancesFromEach(bad, {{SurfacePoint{0, 0.1, 0.1}}}, 1), InputError);
}
