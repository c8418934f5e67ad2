// Moving surface points across triangles (LimitSurface::trace, section 3.5 of the seed paper).
#include "core/util/input_error.h"
#include "tests/core/surface_test_support.h"

#include <gtest/gtest.h>

using namespace cw::core;
using namespace cw::test;

namespace {

Eigen::Vector2d randomDirection(std::mt19937& rng, double length) {
  const double a = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);
  return {length * std::cos(a), length * std::sin(a)};
}

bool insideTriangle(const SurfacePoint& p) { return p.u >= 0 && p.v >= 0 && p.u + p.v <= 1 + 1e-15; }

/** The flat hexagonal disk: the limit surface of a planar regular lattice is the plane with the
 *  lattice's own affine parameterisation, so a straight parametric path is a straight 3D line
 *  travelled at constant speed, up to the boundary. */
ControlMesh flatDisk() { return makeDiskPatch(8, 0.0); }

int faceNearCentre(const ControlMesh& m) {
  int best = 0;
  double bestDistance = 1e300;
  for (int f = 0; f < m.faceCount(); ++f) {
    const Eigen::Vector3d c = (m.vertices.row(m.faces(f, 0)) + m.vertices.row(m.faces(f, 1)) +
                               m.vertices.row(m.faces(f, 2))).transpose() / 3.0;
    if (c.norm() < bestDistance) bestDistance = c.norm(), best = f;
  }
  return best;
}

}  // namespace

// A long step crosses many triangles; every recorded point is a valid surface point, each
// crossing is the same 3D point seen from both triangles, and consecutive points share a
// triangle, so the path is connected.
TEST(SurfaceTracing, LongStepAcrossManyTrianglesStaysOnTheSurface) {
  for (const auto& [name, mesh] : testMeshes()) {
    if (name == "disk") continue;  // open: long steps run into the boundary (tested below)
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    std::mt19937 rng(5);
    int longest = 0;
    for (const SurfacePoint& start : randomPoints(mesh, 40, 9)) {
      const TraceResult r = s.trace(start, randomDirection(rng, 6.0), {.recordPath = true});
      ASSERT_EQ(r.status, TraceStatus::Completed);
      EXPECT_EQ(r.remaining, 0.0);
      longest = std::max(longest, r.edgeCrossings);
      ASSERT_EQ(r.path.size(), static_cast<std::size_t>(r.edgeCrossings + r.vertexCrossings + 2));
      EXPECT_EQ(r.path.front(), start);
      EXPECT_EQ(r.path.back(), r.point);
      for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
        ASSERT_TRUE(insideTriangle(r.path[i + 1]));
        const auto same = s.expressInFace(r.path[i + 1], r.path[i].face);
        if (i + 2 < r.path.size()) {
          ASSERT_TRUE(same.has_value()) << "path point " << i + 1 << " is not on triangle " << r.path[i].face;
          EXPECT_LT((s.position(*same) - s.position(r.path[i + 1])).norm(), 1e-12 * s.scale());
        }
      }
    }
    EXPECT_GT(longest, 10);
  }
}

// Tracing back from the end with the carried direction reversed retraces the path.
TEST(SurfaceTracing, ForwardThenBackwardReturnsToTheStart) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    std::mt19937 rng(12);
    int compared = 0, crossings = 0;
    for (const SurfacePoint& start : randomPoints(mesh, 200, 21)) {
      const TraceResult there = s.trace(start, randomDirection(rng, name == "disk" ? 0.8 : 3.0));
      if (there.status != TraceStatus::Completed) continue;  // stopped on the disk's boundary
      const TraceResult back = s.trace(there.point, -there.direction);
      ASSERT_EQ(back.status, TraceStatus::Completed);
      const auto q = s.expressInFace(back.point, start.face);
      ASSERT_TRUE(q.has_value()) << "came back to triangle " << back.point.face << ", not " << start.face;
      EXPECT_NEAR(q->u, start.u, 1e-9);
      EXPECT_NEAR(q->v, start.v, 1e-9);
      EXPECT_EQ(back.edgeCrossings, there.edgeCrossings);
      ++compared;
      crossings += there.edgeCrossings;
    }
    EXPECT_GT(compared, 100);
    EXPECT_GT(crossings, compared);
  }
}

// |x(end) - x(start)| = |J dp| + O(|dp|^2), also when the step crosses an edge: the carried
// direction keeps the 3D velocity (converting dp by the parametric gluing alone would not).
TEST(SurfaceTracing, LengthTravelledMatchesTheJacobianToFirstOrder) {
  const LimitSurface s(bunny());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const int f = std::uniform_int_distribution<int>(0, bunny().faceCount() - 1)(rng);
    const SurfacePoint onEdge{f, std::uniform_real_distribution<double>(0.2, 0.8)(rng), 0.0};  // on edge 0
    const Eigen::Vector2d dir = Eigen::Vector2d(std::uniform_real_distribution<double>(-0.5, 0.5)(rng), -1.0)
                                    .normalized();  // leaves through edge 0
    for (double h : {1e-2, 1e-3, 1e-4}) {
      // Start half a step inside, so the step crosses the edge halfway.
      const SurfacePoint start{f, onEdge.u - 0.5 * h * dir.x(), onEdge.v - 0.5 * h * dir.y()};
      const SurfaceEval e = s.evaluate(start);
      const TraceResult r = s.trace(start, h * dir);
      ASSERT_EQ(r.edgeCrossings, 1);
      const double travelled = (s.position(r.point) - e.x).norm();
      const double predicted = (jacobianOf(e) * (h * dir)).norm();
      // The 3D velocity changes by x_dd h^2 over the step, so the relative error is at most
      // about h |x_dd| / (2 |x_d|), with x_d, x_dd the directional derivatives on either side.
      const auto curvatureRatio = [](const SurfaceEval& ev, const Eigen::Vector2d& d) {
        const Eigen::Vector3d xdd = d.x() * d.x() * ev.xuu + 2 * d.x() * d.y() * ev.xuv + d.y() * d.y() * ev.xvv;
        return xdd.norm() / (jacobianOf(ev) * d).norm();
      };
      const double bound =
          h * std::max(curvatureRatio(e, dir), curvatureRatio(s.evaluate(r.point), r.direction / h));
      EXPECT_LT(std::abs(travelled - predicted) / predicted, bound + 1e-12) << "step " << h;
    }
  }
}

// On the flat lattice the traced path must be exactly the straight 3D line, including paths
// that run exactly through vertices and along edges.
TEST(SurfaceTracing, FollowsStraightLinesOnAFlatRegularMeshThroughVerticesAndAlongEdges) {
  const ControlMesh mesh = flatDisk();
  const LimitSurface s(mesh);
  const int f = faceNearCentre(mesh);
  struct Case {
    SurfacePoint start;
    Eigen::Vector2d dp;
    int minVertexCrossings;
  };
  const std::vector<Case> cases = {
      {{f, 0.2, 0.3}, {0.9, -0.4}, 0},      // generic
      {{f, 0.25, 0.25}, {-1.5, -1.5}, 1},   // through corner 0 and beyond
      {{f, 0.5, 0.0}, {2.5, 0.0}, 2},       // along edge 0, through vertices
      {{f, 0.0, 0.0}, {1.5, 1.5}, 1},       // from a vertex across the face, through a vertex beyond
      {{f, 1.0 / 3, 1.0 / 3}, {2.0, -1.0}, 1},  // along a lattice line through corner 1
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "start u " << c.start.u << " v " << c.start.v << " dp " << c.dp.transpose());
    const SurfaceEval e = s.evaluate(c.start);
    const TraceResult r = s.trace(c.start, c.dp);
    ASSERT_EQ(r.status, TraceStatus::Completed);
    EXPECT_GE(r.vertexCrossings, c.minVertexCrossings);
    const Eigen::Vector3d expected = e.x + jacobianOf(e) * c.dp;
    EXPECT_LT((s.position(r.point) - expected).norm(), 1e-12 * s.scale());
    // The carried direction is the same 3D vector.
    EXPECT_LT((jacobianOf(s.evaluate(r.point)) * r.direction - jacobianOf(e) * c.dp).norm(), 1e-12 * s.scale());
  }
}

// Through an irregular vertex exactly: the path continues in the triangle whose sector holds
// the 3D direction, with the same 3D direction on both sides of the vertex.
TEST(SurfaceTracing, ThroughAnIrregularVertexKeepsTheDirection) {
  const LimitSurface s(bunny());
  const std::vector<int> irregular = irregularVertices(bunny());
  int tested = 0;
  for (std::size_t k = 0; k < irregular.size(); k += 37) {
    const int v = irregular[k];
    for (int f = 0; f < bunny().faceCount(); ++f)
      for (int c = 0; c < 3; ++c) {
        if (bunny().faces(f, c) != v) continue;
        // From the face's centroid straight at the vertex, and on past it.
        const SurfacePoint start = nearCorner(f, c, 1.0 / 3, 1.0 / 3, 1.0 / 3);
        const SurfacePoint corner = cornerPoint(f, c);
        const Eigen::Vector2d dp = 1.2 * Eigen::Vector2d(corner.u - start.u, corner.v - start.v);
        const TraceResult r = s.trace(start, dp, {.recordPath = true});
        ASSERT_EQ(r.status, TraceStatus::Completed);
        ASSERT_EQ(r.vertexCrossings, 1);
        ASSERT_GE(r.path.size(), 3u);
        const SurfacePoint atVertex = r.path[1];  // the first crossing is the vertex
        EXPECT_EQ(bunny().faces(atVertex.face, atVertex.u == 1 ? 1 : atVertex.v == 1 ? 2 : 0), v);
        EXPECT_LT((s.position(atVertex) - s.position(corner)).norm(), 1e-12 * s.scale());
        const Eigen::Vector3d before = (jacobianOf(s.evaluate(corner)) * dp).normalized();
        const Eigen::Vector3d after = (jacobianOf(s.evaluate(atVertex)) * r.direction).normalized();
        EXPECT_GT(before.dot(after), 1 - 1e-9);
        ++tested;
      }
  }
  EXPECT_GT(tested, 100);
}

// At the boundary the point stops on the boundary edge, and the result says how much of the
// step is left.
TEST(SurfaceTracing, StopsOnTheBoundaryAndSaysSo) {
  const ControlMesh mesh = flatDisk();
  const LimitSurface s(mesh);
  const int f = faceNearCentre(mesh);
  const SurfacePoint start{f, 0.3, 0.3};
  const SurfaceEval e = s.evaluate(start);
  // Towards the middle of hexagon sides (corners at 0, 60, ... degrees), away from the corners
  // where the boundary bends.
  for (const double degrees : {30.0, 100.0, 210.0}) {
    SCOPED_TRACE(testing::Message() << "direction " << degrees << " degrees");
    const double a = degrees * M_PI / 180;
    const Eigen::Vector2d dp = 3.0 * jacobianOf(e).householderQr().solve(Eigen::Vector3d(std::cos(a), std::sin(a), 0));
    const TraceResult r = s.trace(start, dp);
    ASSERT_EQ(r.status, TraceStatus::Boundary);
    EXPECT_GT(r.remaining, 0.0);
    EXPECT_LT(r.remaining, 1.0);
    // On a boundary edge of its triangle.
    const double b[3] = {1 - r.point.u - r.point.v, r.point.u, r.point.v};
    bool onBoundary = false;
    for (int c = 0; c < 3; ++c)
      onBoundary |= b[c] == 0.0 && s.adjacency().neighbourFace[r.point.face][(c + 1) % 3] < 0;
    EXPECT_TRUE(onBoundary);
    // Straight line up to there, and the travelled fraction is 1 - remaining.
    const Eigen::Vector3d travelled = s.position(r.point) - e.x;
    const Eigen::Vector3d full = jacobianOf(e) * dp;
    EXPECT_LT((travelled - (1 - r.remaining) * full).norm(), 1e-10 * s.scale());
    // Tracing on from there goes no further.
    const TraceResult again = s.trace(r.point, dp);
    EXPECT_EQ(again.status, TraceStatus::Boundary);
    EXPECT_LT((s.position(again.point) - s.position(r.point)).norm(), 1e-12 * s.scale());
  }
}

TEST(SurfaceTracing, StopsAtABoundaryVertexWhenTheDirectionLeavesTheSurface) {
  const ControlMesh mesh = flatDisk();
  const LimitSurface s(mesh);
  // A boundary vertex with a single-sector-wide fan is a hexagon corner; aim straight out of it.
  const OneRings rings = oneRings(mesh);
  int corner = -1;
  for (int v = 0; v < mesh.vertexCount(); ++v)
    if (rings.boundary[v] && rings.ring[v].size() == 3) corner = v;
  ASSERT_GE(corner, 0);
  const Eigen::Vector3d outward = mesh.vertices.row(corner).transpose().normalized();
  for (int f = 0; f < mesh.faceCount(); ++f)
    for (int c = 0; c < 3; ++c) {
      if (mesh.faces(f, c) != corner) continue;
      const SurfacePoint start = nearCorner(f, c, 0.8, 0.1, 0.1);
      const SurfaceEval e = s.evaluate(start);
      const Eigen::Vector2d toCorner(cornerPoint(f, c).u - start.u, cornerPoint(f, c).v - start.v);
      const TraceResult r = s.trace(start, 3.0 * toCorner);
      EXPECT_EQ(r.status, TraceStatus::Boundary);
      EXPECT_LT((s.position(r.point) - s.position(cornerPoint(f, c))).norm(), 1e-12 * s.scale());
      EXPECT_GT((jacobianOf(e) * toCorner).normalized().dot(outward), 0.0);
    }
}

TEST(SurfaceTracing, GivesUpAfterTheCrossingLimit) {
  const LimitSurface s(makeTorus(1.0, 0.35, 16, 8));
  const TraceResult r = s.trace({0, 0.3, 0.3}, {40.0, 3.0}, {.maxCrossings = 5});
  EXPECT_EQ(r.status, TraceStatus::Stalled);
  EXPECT_GT(r.remaining, 0.0);
  EXPECT_TRUE(insideTriangle(r.point));
}

TEST(SurfaceTracing, ExpressInFaceSharesEdgesAndVerticesOnly) {
  const LimitSurface s(bunny());
  const FaceAdjacency& adj = s.adjacency();
  const int f = 17, g = adj.neighbourFace[f][1];  // across edge 1 (corner 1 -> corner 2)
  const SurfacePoint onEdge{f, 0.3, 0.7};
  const auto q = s.expressInFace(onEdge, g);
  ASSERT_TRUE(q.has_value());
  EXPECT_LT((s.position(*q) - s.position(onEdge)).norm(), 1e-12);
  EXPECT_FALSE(s.expressInFace({f, 0.3, 0.3}, g).has_value());
  const int vertex = bunny().faces(f, 0);
  int fan = 0;
  for (int h = 0; h < bunny().faceCount(); ++h) {
    const auto c = s.expressInFace(cornerPoint(f, 0), h);
    const bool touches = (bunny().faces.row(h).array() == vertex).any();
    EXPECT_EQ(c.has_value(), touches);
    if (c) {
      EXPECT_LT((s.position(*c) - s.position(cornerPoint(f, 0))).norm(), 1e-12);
      ++fan;
    }
  }
  EXPECT_GE(fan, 3);
  EXPECT_THROW((void)s.expressInFace(onEdge, -1), InputError);
}

TEST(SurfaceTracing, RejectsBadInput) {
  const LimitSurface s(makeIcosphere(1));
  EXPECT_THROW((void)s.trace({0, 0.2, 0.2}, {std::nan(""), 0.0}), InputError);
  EXPECT_THROW((void)s.trace({0, 0.2, 0.2}, {0.1, INFINITY}), InputError);
  EXPECT_THROW((void)s.trace({-1, 0.2, 0.2}, {0.1, 0.0}), InputError);
  EXPECT_THROW((void)s.trace({0, 0.9, 0.2}, {0.1, 0.0}), InputError);
  const TraceResult still = s.trace({3, 0.2, 0.1}, {0.0, 0.0});
  EXPECT_EQ(still.status, TraceStatus::Completed);
  EXPECT_EQ(still.point, (SurfacePoint{3, 0.2, 0.1}));
}
