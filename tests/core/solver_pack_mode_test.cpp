// The packing as a designer's tool (seed paper, section 4.3): sizes painted per control vertex,
// Poisson-disk seeding by dart throwing with geodesic distances, a weighted mix of library
// curves, keep-outs, a stop criterion, and results that depend on the seed only.
#include "core/mesh/mesh_import.h"
#include "core/mesh/sample_meshes.h"
#include "core/solver/contact_connections.h"
#include "core/solver/dart_throwing.h"
#include "core/solver/network_queries.h"
#include "core/solver/pack_sphere.h"
#include "core/solver/pack_surface.h"
#include "core/solver/sizing_field.h"
#include "core/util/input_error.h"
#include "tests/core/pack_test_support.h"
#include "tests/test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

using namespace cw::core;
using namespace cw::test;
using Eigen::Vector3d;

namespace {

/** Sizes `small` on the side of the mesh where x is below its middle, `large` on the other. */
std::vector<double> twoSided(const ControlMesh& mesh, double small, double large) {
  const double mid = 0.5 * (mesh.vertices.col(0).minCoeff() + mesh.vertices.col(0).maxCoeff());
  std::vector<double> s(mesh.vertices.rows());
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) s[v] = mesh.vertices(v, 0) < mid ? small : large;
  return s;
}

/** Whether a point is well inside the large side (beyond a band around the middle, where the
 *  interpolated field changes). */
double sideOf(const LimitSurface& surface, const ControlMesh& mesh, const SurfacePoint& p) {
  const double lo = mesh.vertices.col(0).minCoeff(), hi = mesh.vertices.col(0).maxCoeff();
  const double x = (surface.position(p).x() - lo) / (hi - lo);
  return x < 0.4 ? -1 : x > 0.6 ? 1 : 0;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/** The size a packing of n curves at coverage 1.5 would give every curve on the bunny. */
double uniformSize(int n) {
  const LimitSurfaceEmbedding e(bunny());
  return std::sqrt(1.5 * surfaceArea(e) / (n * M_PI));
}

}  // namespace

TEST(SizingField, ReadsTextAndJsonAndNamesWhatIsWrong) {
  EXPECT_EQ(parseSizing("# sizes\n1 2.5,3\n4e-1  # the last\n", 4), (std::vector<double>{1, 2.5, 3, 0.4}));
  EXPECT_EQ(parseSizing("[1, 2, 3]", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(parseSizing(" {\"sizing\": [0.5, 0.25]}", 2), (std::vector<double>{0.5, 0.25}));
  EXPECT_NE(refusal([] { parseSizing("1 2 3", 4); }).find("has 3 values, but the mesh has 4"), std::string::npos);
  EXPECT_NE(refusal([] { parseSizing("1\n2 x3\n", 3); }).find("line 2: \"x3\" is not a number"), std::string::npos);
  EXPECT_NE(refusal([] { parseSizing("1 0 3", 3); }).find("vertex 1 is 0"), std::string::npos);
  EXPECT_NE(refusal([] { parseSizing("1 2 -3", 3); }).find("vertex 2 is -3"), std::string::npos);
  EXPECT_NE(refusal([] { parseSizing("nan 2 3", 3); }).find("vertex 0 is nan"), std::string::npos);
  EXPECT_NE(refusal([] { parseSizing("[1, \"a\"]", 2); }).find("value 1 is not a number"), std::string::npos);
  EXPECT_NE(refusal([] { parseSizing("{\"sizing\": 3}", 1); }).find("expected an array"), std::string::npos);
  EXPECT_NE(refusal([] { parseSizing("[1, 2", 2); }).find("malformed"), std::string::npos);
  EXPECT_NE(refusal([] { loadSizingFile("/nonexistent/s.txt", 1); }).find("cannot read"), std::string::npos);
}

TEST(SizingField, APreparedFieldGivesTheBasisInterpolation) {
  // The sampler's fast path (values at the patch points) against the control vertices' basis
  // weights, on the bunny's irregular vertices too.
  std::vector<double> field(bunnyMesh().vertices.rows());
  for (Eigen::Index v = 0; v < bunnyMesh().vertices.rows(); ++v)
    field[v] = 1 + std::sin(3 * bunnyMesh().vertices(v, 0)) * std::cos(2 * bunnyMesh().vertices(v, 1));
  const SizingSampler sampler(bunny(), field);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < 500; ++k) {
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const SurfacePoint p{int(rng() % bunny().faceCount()), u, v};
    EXPECT_NEAR(sampler.at(p), bunny().evaluateField(field, p).value, 1e-12) << k;
  }
  EXPECT_THROW(bunny().prepareField(std::vector<double>(3, 1.0)), InputError);
}

TEST(SizingField, ACurveTakesTheLengthWeightedMeanOfTheField) {
  // The field 2 + x of the control vertices interpolates, by the same basis as the positions,
  // to 2 + x of the limit surface: a curve's mean is known from its 3D vertices alone.
  const ControlMesh mesh = makeIcosphere(3);
  const LimitSurface surface(mesh);
  std::vector<double> field(mesh.vertices.rows());
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) field[v] = 2 + mesh.vertices(v, 0);
  PackSurfaceOptions o;
  o.curves = 6;
  o.iterations = 0;
  o.seeding = PackSeeding::FarthestPoint;
  const PackSurfaceSetup set = makePackSurface(mesh, o);
  const LimitSurfaceEmbedding e(surface);
  for (const EmbeddedCurve& c : set.network.curves()) {
    const std::vector<Vector3d> x = curvePositions(e, c);
    const std::size_t n = x.size();
    double weighted = 0, length = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double voronoi = 0.5 * ((x[(i + 1) % n] - x[i]).norm() + (x[i] - x[(i + n - 1) % n]).norm());
      weighted += voronoi * (2 + x[i].x()), length += voronoi;
    }
    EXPECT_NEAR(curveSizing(surface, field, c), weighted / length, 1e-9);
  }
}

TEST(DartThrowing, SpacingFollowsTheSizingFieldByGeodesicDistance) {
  const double t = uniformSize(40);
  const std::vector<double> sizing = twoSided(bunnyMesh(), 0.7 * t, 1.4 * t);
  const GeodesicDistance g(bunny(), 2);
  DartThrowingOptions o;
  o.seed = 3;
  const SizingSampler field(bunny(), sizing);
  const DartThrowingResult r = throwDarts(g, [&](const SurfacePoint& p) { return field.at(p); }, {}, o);
  ASSERT_TRUE(r.full);
  const int n = int(r.points.size());
  ASSERT_GT(n, 20);
  std::vector<double> nearestSmall, nearestLarge;
  for (int i = 0; i < n; ++i) {
    const SurfacePoint from[] = {r.points[i]};
    const std::vector<double> d = g.distances(from, r.points);
    double nearest = INFINITY;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      nearest = std::min(nearest, d[j]);
      // Within the heat method's first-order error (a few percent at this level).
      EXPECT_GE(d[j], 0.9 * 0.5 * (r.sizes[i] + r.sizes[j])) << i << " " << j;
    }
    const double side = sideOf(bunny(), bunnyMesh(), r.points[i]);
    if (side < 0) nearestSmall.push_back(nearest);
    if (side > 0) nearestLarge.push_back(nearest);
  }
  ASSERT_GT(nearestSmall.size(), 5u);
  ASSERT_GT(nearestLarge.size(), 3u);
  // Painted twice as large, spaced about twice as far.
  EXPECT_NEAR(median(nearestLarge) / median(nearestSmall), 2.0, 0.4);
}

TEST(DartThrowing, TheSeedNamesTheResult) {
  const GeodesicDistance g(bunny(), 1);
  const double t = uniformSize(30);
  DartThrowingOptions o;
  o.count = 30;
  o.seed = 11;
  const auto size = [&](const SurfacePoint&) { return t; };
  const DartThrowingResult a = throwDarts(g, size, {}, o), b = throwDarts(g, size, {}, o);
  o.seed = 12;
  const DartThrowingResult c = throwDarts(g, size, {}, o);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.points.size(), 30u);
  EXPECT_NE(a.points, c.points);
}

TEST(PackMode, GrowsWithoutCrossingToThePaintedSizes) {
  const double t = uniformSize(30);
  PackSurfaceOptions o;
  o.curves = 30;
  o.iterations = 120;
  o.sizing = twoSided(bunnyMesh(), 0.7 * t, 1.4 * t);
  int checked = 0;
  const PackSurfaceResult r = packSurface(bunnyMesh(), o, [&](const PackStep& s) {
    // Every iteration, independently of the solver's own distances: no pair within d_min.
    EXPECT_EQ(pairsCloserThan(positions(s.surface, s.network), s.network.parameters().dMin()), 0) << s.iteration;
    ++checked;
    return true;
  });
  EXPECT_EQ(checked, int(r.energy.size()));
  ASSERT_EQ(r.network.curveCount(), 30);
  EXPECT_GT(r.coverage.back(), 2 * r.coverage.front());
  for (std::size_t k = 1; k < r.coverage.size(); ++k) EXPECT_GE(r.coverage[k], 0.98 * r.coverage[k - 1]) << k;
  std::vector<double> small, large;
  for (int c = 0; c < 30; ++c) {
    const double side = sideOf(bunny(), bunnyMesh(), r.centres[c]);
    if (side < 0) small.push_back(r.network.curve(c).scale);
    if (side > 0) large.push_back(r.network.curve(c).scale);
    // The target follows the field where the curve is now.
    EXPECT_NEAR(*r.network.curve(c).targetScale, curveSizing(bunny(), o.sizing, r.network.curve(c)),
                1e-9 * t);
  }
  ASSERT_GE(small.size(), 3u);
  ASSERT_GE(large.size(), 2u);
  EXPECT_NEAR(median(large) / median(small), 2.0, 0.4);
}

TEST(PackMode, OnTheBunnyMostOfTheGrowthIsDoneInAThirdOfTheRun) {
  // The surface term of the Hessian, projected (HessianModel::ProjectedSurface), needs no
  // large regulariser on the bunny's saddles: growth there is as quick as on a sphere. With the
  // exact term the coverage after 150 steps was under half of that after 450 (0.165 of 0.356).
  PackSurfaceOptions o;
  o.curves = 100;
  o.iterations = 450;
  const PackSurfaceResult r = packSurface(bunnyMesh(), o);
  ASSERT_EQ(r.coverage.size(), 450u);
  EXPECT_GT(r.coverage[149], 0.7 * r.coverage.back());
  EXPECT_GT(r.coverage.back(), 0.55);
  EXPECT_EQ(r.rejectedSteps, 0);
}

TEST(PackMode, AThreeToOneMixGivesThatRatioOfCurves) {
  const std::vector<PackShape> shapes = packShapesByName(CurveLibrary{}, {{"heart", 3}, {"Circle", 1}}, 31);
  ASSERT_EQ(shapes.size(), 2u);
  EXPECT_EQ(shapes[0].name, "Heart");
  EXPECT_NEAR(shapes[0].area(), M_PI, 1e-9);  // sizes mean the radius of the circle of that area
  const std::vector<int> kinds = assignShapes(shapes, 1000, 5);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), 0), 750);
  EXPECT_NE(assignShapes(shapes, 1000, 6), kinds);  // the order is shuffled by the seed

  PackSurfaceOptions o;
  o.curves = 24;
  o.iterations = 2;
  o.shapes = shapes;
  o.orientation = PackOrientation::Random;
  const PackSurfaceResult r = packSurface(makeIcosphere(3), o);
  ASSERT_EQ(r.network.curveCount(), 24);
  int hearts = 0;
  for (int c = 0; c < 24; ++c) {
    hearts += r.shapeOf[c] == 0;
    EXPECT_EQ(r.network.curve(c).rest.vertexCount(), int(shapes[r.shapeOf[c]].polygon.size()));
  }
  EXPECT_EQ(hearts, 18);
}

TEST(PackMode, KeepOutsNeverMoveAndNothingOverlapsThem) {
  const ControlMesh mesh = makeIcosphere(3);
  const LimitSurface surface(mesh);
  PackSurfaceOptions first;
  first.curves = 2;
  first.iterations = 30;
  Network kept = packSurface(mesh, first).network;
  kept.setLocked(0, true);

  PackSurfaceOptions o;
  o.curves = 16;
  o.iterations = 60;
  o.keepOuts = kept;
  const PackSurfaceResult r = packSurface(mesh, o);
  ASSERT_EQ(r.keptCurves, 2);
  ASSERT_EQ(r.network.curveCount(), 18);
  for (int c = 0; c < 2; ++c) EXPECT_EQ(r.network.curve(c), kept.curve(c)) << c;
  EXPECT_TRUE(r.network.isLocked(0));
  const auto x = positions(surface, r.network);
  EXPECT_EQ(pairsCloserThan(x, r.dMin), 0);
  // Packed around them: the packed curves grew, and some came into contact with a keep-out.
  int touching = 0;
  for (int c = 2; c < 18; ++c)
    for (int k = 0; k < 2; ++k) touching += pairsCloserThan({x[k], x[c]}, r.network.parameters().dMax);
  EXPECT_GT(touching, 0);
}

TEST(PackMode, TouchingCurvesBecomeConnectionsAtTheirClosestPoints) {
  const ControlMesh mesh = makeIcosphere(3);
  const LimitSurface surface(mesh);
  const LimitSurfaceEmbedding e(surface);
  PackSurfaceOptions o;
  o.curves = 14;
  o.iterations = 80;
  Network net = packSurface(mesh, o).network;
  const double reach = net.parameters().dMax;
  const std::vector<Connection> found = contactConnections(e, net, reach);
  ASSERT_FALSE(found.empty());
  const auto x = positions(surface, net);
  for (const Connection& c : found) {
    EXPECT_LT(c.curveA, c.curveB);
    const Vector3d a = pointAtParameter(net.curve(c.curveA), x[c.curveA], c.tA);
    const Vector3d b = pointAtParameter(net.curve(c.curveB), x[c.curveB], c.tB);
    EXPECT_LT((a - b).norm(), reach);
    // The closest points: no vertex of one curve is nearer to the other's point.
    for (const Vector3d& p : x[c.curveA]) EXPECT_GE((p - b).norm(), (a - b).norm() - 1e-9);
    // Each pair that touches is found: the exact check agrees on the pair.
    EXPECT_EQ(pairsCloserThan({x[c.curveA], x[c.curveB]}, reach), 1);
  }
  int touchingPairs = 0;
  for (int a = 0; a < net.curveCount(); ++a)
    for (int b = a + 1; b < net.curveCount(); ++b) touchingPairs += pairsCloserThan({x[a], x[b]}, reach);
  EXPECT_EQ(int(found.size()), touchingPairs);
  for (const Connection& c : found) net.addConnection(c);
  EXPECT_TRUE(contactConnections(e, net, reach).empty());  // connected pairs are not offered again
}

TEST(PackMode, TheSameSeedGivesTheSameBitsOnOneAndTwoThreads) {
  const double t = uniformSize(12);
  PackSurfaceOptions o;
  o.curves = 12;
  o.iterations = 25;
  o.sizing = twoSided(bunnyMesh(), 0.8 * t, 1.2 * t);
  o.orientation = PackOrientation::Random;
  o.seed = 42;
  o.threads = 1;
  const PackSurfaceResult one = packSurface(bunnyMesh(), o);
  o.threads = 2;
  const PackSurfaceResult two = packSurface(bunnyMesh(), o);
  EXPECT_TRUE(one.network == two.network);
  EXPECT_EQ(one.energy, two.energy);
  o.seed = 43;
  EXPECT_FALSE(packSurface(bunnyMesh(), o).network == one.network);
}

TEST(PackMode, SeedingReportsItsProgressAndStopsWhenAsked) {
  const ControlMesh mesh = makeIcosphere(3);
  PackSurfaceOptions o;
  o.curves = 30;
  std::vector<double> seen;
  const auto set = makePackSurface(mesh, o, [&](double f) { return seen.push_back(f), true; });
  ASSERT_TRUE(set.has_value());
  EXPECT_EQ(set->network.curveCount(), 30);
  ASSERT_GT(seen.size(), 30u);  // at least once a curve
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_GE(seen.front(), 0.0);
  // Stopped halfway: nothing comes back.
  int calls = 0;
  EXPECT_FALSE(makePackSurface(mesh, o, [&](double f) { return ++calls, f < 0.5; }).has_value());
  EXPECT_LT(calls, int(seen.size()));
}

TEST(PackMode, StopsOnceTheEnergySettles) {
  PackSurfaceOptions o;
  o.curves = 8;
  o.iterations = 400;
  o.untilRelativeChange = 1e-3;
  const PackSurfaceResult r = packSurface(makeIcosphere(2), o);
  EXPECT_TRUE(r.settled || r.converged);
  ASSERT_LT(int(r.energy.size()), 400);
  const std::size_t k = r.energy.size();
  if (r.settled) {
    EXPECT_LT(r.energy[k - 1 - kPackSettleWindow] - r.energy[k - 1], 1e-3 * std::abs(r.energy[k - 1]));
  }
}

TEST(PackMode, CurvatureOrientationFollowsThePrincipalDirection) {
  // An ellipsoid three times as long in x: on its side, the strongest bending is around x.
  ControlMesh mesh = makeIcosphere(3);
  mesh.vertices.col(0) *= 3.0;
  const LimitSurface surface(mesh);
  const ClosestPoint side = surface.closestPoint(Vector3d(0, 0, 2));
  const auto [dir, k] = principalDirection(surface, side.point);
  EXPECT_GT(std::abs(dir.y()), 0.95);
  EXPECT_NEAR(std::abs(k), 1.0 / surface.position(side.point).z(), 0.2);
  const Vector3d fixed = packDirection(surface, side.point, PackOrientation::Fixed, Vector3d::UnitX(), 0);
  EXPECT_GT(std::abs(fixed.x()), 0.95);
}

TEST(PackMode, RefusesBadInputAndSaysWhy) {
  const ControlMesh mesh = makeIcosphere(2);
  auto refused = [&](auto change) {
    PackSurfaceOptions o;
    o.curves = 5;
    o.iterations = 1;
    change(o);
    return refusal([&] { makePackSurface(mesh, o); });
  };
  const int n = int(mesh.vertices.rows());
  EXPECT_NE(refused([&](auto& o) { o.sizing.assign(n, 0.3); o.sizing[4] = 0; }).find("vertex 4 is 0"), std::string::npos);
  EXPECT_NE(refused([&](auto& o) { o.sizing.assign(n, 0.3); o.sizing[2] = -1; }).find("vertex 2 is -1"), std::string::npos);
  EXPECT_NE(refused([&](auto& o) { o.sizing.assign(n, NAN); }).find("vertex 0 is nan"), std::string::npos);
  EXPECT_NE(refused([&](auto& o) { o.sizing.assign(n - 1, 0.3); }).find("control vertices"), std::string::npos);
  EXPECT_NE(refused([&](auto& o) { o.sizing.assign(n, 0.001); }).find("mostly rod"), std::string::npos);
  const std::string tooMany = refused([&](auto& o) { o.sizing.assign(n, 0.5); o.curves = 400; });
  EXPECT_NE(tooMany.find("holds about"), std::string::npos) << tooMany;
  EXPECT_NE(refused([&](auto& o) { o.density = 0.5; }).find("needs a sizing field"), std::string::npos);
  EXPECT_NE(refused([&](auto& o) { o.density = 1.5; }).find("density"), std::string::npos);
  EXPECT_NE(refused([&](auto& o) { o.untilRelativeChange = NAN; }).find("stop criterion"), std::string::npos);
  EXPECT_NE(refused([&](auto& o) { o.shapes = {circleShape(20)}; o.shapes[0].weight = 0; }).find("weight"),
            std::string::npos);

  EXPECT_NE(refusal([] { parseMixEntry("heart:0"); }).find("positive"), std::string::npos);
  EXPECT_NE(refusal([] { parseMixEntry("heart:-2"); }).find("positive"), std::string::npos);
  EXPECT_NE(refusal([] { parseMixEntry("heart:x"); }).find("positive"), std::string::npos);
  EXPECT_NE(refusal([] { parseMixEntry(":2"); }).find("empty"), std::string::npos);
  EXPECT_EQ(parseMixEntry("Heart"), (std::pair<std::string, double>{"Heart", 1.0}));
  const std::string unknown = refusal([] { packShapesByName(CurveLibrary{}, {{"hexagon", 1}}, 0); });
  EXPECT_NE(unknown.find("unknown curve \"hexagon\" (the project's library is empty)"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("Heart"), std::string::npos);
  EXPECT_NE(refusal([] { packShapesByName(CurveLibrary{}, {{"wave", 1}}, 0); }).find("open"), std::string::npos);
}
