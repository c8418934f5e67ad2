#include "core/analysis/network_analysis.h"
#include "core/analysis/network_to_rods.h"
#include "core/analysis/stability_analysis.h"
#include "core/mesh/sample_meshes.h"
#include "core/util/input_error.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace cw::core;

namespace {

constexpr double kScale = 40.0;  // mm per model unit

/** A circle of `n` vertices about direction `axis` on the surface: points of a cone of half
 *  angle `angle` pulled onto the surface by closest point, rest shape a flat circle of the same
 *  length. */
EmbeddedCurve circleOn(const LimitSurface& s, const Eigen::Vector3d& axis, double angle, int n) {
  const Eigen::Vector3d c = axis.normalized(), u = c.unitOrthogonal(), v = c.cross(u);
  EmbeddedCurve curve;
  std::vector<Eigen::Vector2d> flat;
  const double r = 0.7 * std::sin(angle);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    const Eigen::Vector3d d = std::cos(angle) * c + std::sin(angle) * (std::cos(a) * u + std::sin(a) * v);
    curve.points.push_back(s.closestPoint(0.7 * d).point);
    flat.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  curve.rest = makeRestShape(flat, true);
  return curve;
}

struct Fixture {
  LimitSurface surface{makeIcosphere(2)};
  LimitSurfaceEmbedding embedding{surface};
  Network network{surface.faceCount()};
  Fixture() {
    // Two circles side by side, connected where they meet: at each one's vertex nearest the
    // other's centre.
    const Eigen::Vector3d c0(1, 0, 0), c1(std::cos(0.6), std::sin(0.6), 0);
    network.addCurve(circleOn(surface, c0, 0.3, 48));
    network.addCurve(circleOn(surface, c1, 0.3, 48));
    network.addConnection({0, network.curve(0).rest.arcLength[nearest(0, c1)], 1,
                           network.curve(1).rest.arcLength[nearest(1, c0)]});
  }
  int nearest(int curve, const Eigen::Vector3d& direction) const {
    int best = 0;
    for (int i = 0; i < static_cast<int>(network.curve(curve).points.size()); ++i)
      if (surface.position(network.curve(curve).points[i]).normalized().dot(direction) >
          surface.position(network.curve(curve).points[best]).normalized().dot(direction))
        best = i;
    return best;
  }
};

}  // namespace

TEST(NetworkToRods, CurvesAndConnectionsInMillimetres) {
  const Fixture f;
  NetworkRodOptions o;
  o.millimetresPerUnit = kScale;
  const NetworkRods rods = networkToRods(f.network, f.embedding, o);
  ASSERT_EQ(rods.input.curves.size(), 2u);
  EXPECT_NEAR(rods.input.rodRadius, f.network.parameters().rodRadius * kScale, 1e-12);
  for (int c = 0; c < 2; ++c) {
    const Polyline3& line = rods.input.curves[c];
    EXPECT_TRUE(line.closed);
    ASSERT_EQ(line.points.size(), f.network.curve(c).points.size());
    for (std::size_t i = 0; i < line.points.size(); ++i) {
      EXPECT_TRUE(line.points[i].isApprox(kScale * f.surface.position(f.network.curve(c).points[i]), 1e-12));
      EXPECT_NEAR(line.normals[i].norm(), 1.0, 1e-12);
      EXPECT_GT(line.normals[i].dot(line.points[i].normalized()), 0.9);  // outward on a sphere-like surface
    }
  }
  // The junction's sites are the connection's points, on the 3D polylines.
  ASSERT_EQ(rods.input.junctions.size(), 1u);
  const Connection& conn = f.network.connections()[0];
  const Junction& j = rods.input.junctions[0];
  for (const auto& [site, curve, t] : {std::tuple{j.members[0], conn.curveA, conn.tA}, std::tuple{j.members[1], conn.curveB, conn.tB}}) {
    EXPECT_EQ(site.curve, curve);
    const EmbeddedCurve& ec = f.network.curve(curve);
    const CurveLocation loc = locateOnCurve(ec.rest, t);
    const Eigen::Vector3d a = f.surface.position(ec.points[ec.rest.edgeStart(loc.edge)]);
    const Eigen::Vector3d b = f.surface.position(ec.points[ec.rest.edgeEnd(loc.edge)]);
    EXPECT_TRUE(rods.input.pointAt(site.curve, site.t).isApprox(kScale * ((1 - loc.weight) * a + loc.weight * b), 1e-9));
  }
  // And back: the junction sites are the connection's rest arc lengths.
  EXPECT_NEAR(rods.restArcLength(j.members[0]), conn.tA, 1e-9 * f.network.curve(0).rest.length);
  EXPECT_NEAR(rods.restArcLength(j.members[1]), conn.tB, 1e-9 * f.network.curve(1).rest.length);
  o.millimetresPerUnit = 0.0;
  EXPECT_THROW(networkToRods(f.network, f.embedding, o), InputError);
}

TEST(NetworkToRods, ContactsBecomeConnectionsAtTheSamePlaces) {
  Fixture f;
  // Without the explicit connection the two circles still touch (on the Loop limit, which is
  // not quite a sphere, they cross slightly: a contact at each crossing).
  f.network.removeConnection(0);
  NetworkRodOptions o;
  o.millimetresPerUnit = kScale;
  const NetworkRods rods = networkToRods(f.network, f.embedding, o);
  const std::vector<RodContact> contacts = findContacts(rods.input);
  ASSERT_FALSE(contacts.empty());
  const std::vector<Connection> conns = contactsToConnections(rods, contacts);
  ASSERT_EQ(conns.size(), contacts.size());
  for (const Connection& c : conns) f.network.addConnection(c);  // valid for the network
  const NetworkRods again = networkToRods(f.network, f.embedding, o);
  ASSERT_EQ(again.input.junctions.size(), contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const RodSite& s = again.input.junctions[i].members[k];
      const RodSite& c = k == 0 ? contacts[i].a : contacts[i].b;
      EXPECT_EQ(s.curve, c.curve);
      EXPECT_TRUE(again.input.pointAt(s.curve, s.t).isApprox(rods.input.pointAt(c.curve, c.t), 1e-9));
    }
  // Converted, the contact is now an explicit junction and no longer a contact.
  EXPECT_TRUE(findContacts(again.input).empty());
}

TEST(NetworkToRods, HeatMethodGeodesicsInMillimetres) {
  const Fixture f;
  NetworkRodOptions o;
  o.millimetresPerUnit = kScale;
  const NetworkRods rods = networkToRods(f.network, f.embedding, o);
  const GeodesicDistance heat(f.surface, 4);
  const GeodesicDistances geo = surfaceGeodesics(rods, heat);
  // Between the two circles' far sides: on a near-sphere the geodesic is the great-circle arc.
  const GeodesicEnd a{{0, 0.0}, rods.input.pointAt(0, 0.0)};
  std::vector<GeodesicEnd> targets;
  for (int k = 0; k < 10; ++k) {
    const double t = 0.1 * k * rods.input.curveLength(1);
    targets.push_back({{1, t}, rods.input.pointAt(1, t)});
  }
  std::vector<GeodesicQuery> batch{{a, targets, {}}};
  ASSERT_TRUE(geo(batch, {}));
  const std::vector<double>& d = batch[0].distances;
  ASSERT_EQ(d.size(), targets.size());
  int far = 0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Eigen::Vector3d p = a.position, q = targets[i].position;
    const double radius = 0.5 * (p.norm() + q.norm());
    const double arc = radius * std::atan2(p.cross(q).norm(), p.dot(q));
    if (arc < 5.0) continue;  // first-order accuracy: compare where the error is relatively small
    ++far;
    EXPECT_NEAR(d[i], arc, 0.05 * arc) << "target " << i;
  }
  EXPECT_GE(far, 5);
}

TEST(NetworkToRods, ParallelHeatSolvesGiveTheSerialDistances) {
  const Fixture f;
  NetworkRodOptions o;
  o.millimetresPerUnit = kScale;
  const NetworkRods rods = networkToRods(f.network, f.embedding, o);
  // Every curve vertex a source, its targets the vertices of either curve within 3 mm.
  std::vector<GeodesicQuery> queries;
  for (int c = 0; c < 2; ++c)
    for (double t0 : rods.arcLength[c]) {
      GeodesicQuery q{{{c, t0}, rods.input.pointAt(c, t0)}, {}, {}};
      for (int c2 = 0; c2 < 2; ++c2)
        for (double t : rods.arcLength[c2]) {
          const Eigen::Vector3d x = rods.input.pointAt(c2, t);
          const double d = (x - q.source.position).norm();
          if (d > 0 && d < 3.0) q.targets.push_back({{c2, t}, x});
        }
      if (!q.targets.empty()) queries.push_back(std::move(q));
    }
  ASSERT_GT(queries.size(), 80u);
  const GeodesicDistance parallel(f.surface, 3), serial(f.surface, 3);
  std::vector<double> progress;
  ASSERT_TRUE(surfaceGeodesics(rods, parallel, 3)(queries, [&](double p) {
    progress.push_back(p);
    return true;
  }));
  EXPECT_EQ(parallel.solveCount(), static_cast<int>(queries.size()));
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  for (const GeodesicQuery& q : queries) {
    const SurfacePoint from = rods.nearestSurfacePoint(q.source.site);
    std::vector<SurfacePoint> to;
    for (const GeodesicEnd& t : q.targets) to.push_back(rods.nearestSurfacePoint(t.site));
    const std::vector<double> ref = serial.distances(std::span<const SurfacePoint>(&from, 1), to);
    ASSERT_EQ(q.distances.size(), ref.size());
    for (std::size_t k = 0; k < ref.size(); ++k) EXPECT_EQ(q.distances[k], kScale * ref[k]);  // the same solves
  }
  // Cancelling stops the workers and reports it; bad thread counts are refused.
  int calls = 0;
  EXPECT_FALSE(surfaceGeodesics(rods, parallel, 2)(queries, [&](double) { return ++calls < 3; }));
  EXPECT_LT(parallel.solveCount(), 2 * static_cast<int>(queries.size()));
  EXPECT_THROW(surfaceGeodesics(rods, parallel, -1), InputError);
  EXPECT_THROW(parallel.distancesFromEach({}, {{}}, 1), InputError);
}

TEST(NetworkToRods, AnalysisRunsOnTheConvertedNetwork) {
  const Fixture f;
  NetworkRodOptions o;
  o.millimetresPerUnit = kScale;
  const NetworkRods rods = networkToRods(f.network, f.embedding, o);
  const GeodesicDistance heat(f.surface, 3);
  StabilityOptions so;
  so.virtualEdges.radius = 6.0;
  so.modal.modeCount = 10;
  const auto r = analyzeStability(rods.input, so, surfaceGeodesics(rods, heat));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->model->components().size(), 1u);  // the connection joins the two circles
  EXPECT_EQ(r->modal.rigidModesExcluded, 6);
  EXPECT_EQ(r->modal.mechanismCount, 0);
  EXPECT_FALSE(r->virtualEdges.empty());
  EXPECT_FALSE(r->weakSpots.empty());
}

// The one set-up the Analysis dock and `curvework-cli analyze` both start from: the dock's
// fields in their units, scaled by the print's size over the surface's.
TEST(AnalysisSetup, TakesTheParametersInTheirUnitsAndScalesByThePrintedSize) {
  const LimitSurface surface(makeIcosphere(1));
  AnalysisParameters a;
  a.youngsModulusMpa = 2500;
  a.poissonRatio = 0.3;
  a.densityGPerCm3 = 1.2;
  a.rodRadiusMm = 0.6;
  a.searchRadiusMm = 7;
  const NetworkAnalysisSetup s = analysisSetup(a, 80.0, surface);
  EXPECT_DOUBLE_EQ(s.rods.millimetresPerUnit, 80.0 / surface.scale());
  EXPECT_EQ(s.rods.material.youngsModulus, 2500);
  EXPECT_EQ(s.rods.material.poissonRatio, 0.3);
  EXPECT_DOUBLE_EQ(s.rods.material.density, 1.2e-9);  // t/mm^3
  EXPECT_EQ(s.rods.rodRadius, 0.6);
  EXPECT_EQ(s.searchRadiusMm, 7);
  EXPECT_EQ(s.geodesics, NetworkAnalysisSetup{}.geodesics);
  EXPECT_THROW((void)analysisSetup(a, 0.0, surface), InputError);
}
