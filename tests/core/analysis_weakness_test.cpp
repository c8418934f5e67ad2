#include "core/analysis/stability_analysis.h"
#include "core/util/input_error.h"
#include "tests/core/analysis_networks.h"

#include <Eigen/QR>
#include <gtest/gtest.h>

#include <cmath>

using namespace cw::core;
using namespace cw::test;

namespace {

StabilityOptions hemisphereOptions(ModeScaling scaling = ModeScaling::UnitEnergy) {
  StabilityOptions o;
  o.model.segmentLength = 2.0;
  o.virtualEdges.radius = 20.0;  // reaches across the 24-degree gap (chord 16.6 mm)
  o.scaling = scaling;
  return o;
}

/** Least-squares rigid motion (translation, rotation about the origin) of a set of nodes under
 *  nodal displacements u, and the relative residual of the fit. */
struct RigidFit {
  Eigen::Vector3d translation, rotation;
  double residual = 0.0, norm = 0.0;
};
RigidFit fitRigid(const RodModel& m, const std::vector<Eigen::Vector3d>& u, const std::vector<int>& inputCurves) {
  std::vector<int> nodes;
  for (int c : inputCurves)
    for (int n : m.curves()[m.curveOfInput(c)].nodes) nodes.push_back(n);
  Eigen::MatrixXd a(3 * nodes.size(), 6);
  Eigen::VectorXd b(3 * nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const Eigen::Vector3d x = m.nodes()[nodes[k]].rest;
    a.block<3, 3>(3 * k, 0).setIdentity();
    Eigen::Matrix3d cross;  // w x x = -[x]x w
    cross << 0, x.z(), -x.y(), -x.z(), 0, x.x(), x.y(), -x.x(), 0;
    a.block<3, 3>(3 * k, 3) = cross;
    b.segment<3>(3 * k) = u[nodes[k]];
  }
  const Eigen::VectorXd s = a.colPivHouseholderQr().solve(b);
  return {s.head<3>(), s.tail<3>(), (a * s - b).squaredNorm(), b.squaredNorm()};
}

Eigen::Vector3d midpoint(const RodModel& m, const VirtualEdge& e) { return 0.5 * (m.nodes()[e.a].rest + m.nodes()[e.b].rest); }

class HemispheresTest : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    net = new Hemispheres(twoHemispheres());
    report = new StabilityReport(*analyzeStability(net->input, hemisphereOptions(), sphereDistances({0, 0, 0}, net->radius)));
  }
  static void TearDownTestSuite() {
    delete report;
    delete net;
  }
  static Hemispheres* net;
  static StabilityReport* report;
};
Hemispheres* HemispheresTest::net = nullptr;
StabilityReport* HemispheresTest::report = nullptr;

}  // namespace

TEST_F(HemispheresTest, ModelIsOnePieceWithRigidJunctions) {
  const RodModel& m = *report->model;
  EXPECT_EQ(m.components().size(), 1u);
  EXPECT_EQ(m.bodies().size(), 64u);  // 2 x 32 crossings; the joining curve ends in two of them
  EXPECT_EQ(report->modal.rigidModesExcluded, 6);
  EXPECT_EQ(report->modal.mechanismCount, 0);
  EXPECT_EQ(report->modal.eigenvalues.size(), 20);
}

TEST_F(HemispheresTest, LowestModesAreRelativeRotationsOfTheHalves) {
  const RodModel& m = *report->model;
  // The three lowest modes move each half as a rigid body (the joining curve bends and twists),
  // turning one half against the other about three different axes: hinge, twist about the pole,
  // twist about the joining curve.
  Eigen::Matrix3d axes;
  for (int i = 0; i < 3; ++i) {
    const auto u = nodeDisplacements(m, report->modal.modes.col(i));
    const RigidFit up = fitRigid(m, u, net->upper), down = fitRigid(m, u, net->lower);
    EXPECT_LT(std::sqrt((up.residual + down.residual) / (up.norm + down.norm)), 0.1) << "mode " << i;
    axes.col(i) = (up.rotation - down.rotation).normalized();
  }
  EXPECT_GT(std::abs(axes.determinant()), 0.95);  // three (nearly) orthogonal axes
  // Everything above deforms the halves themselves.
  for (int i = 3; i < 6; ++i) {
    const auto u = nodeDisplacements(m, report->modal.modes.col(i));
    const RigidFit up = fitRigid(m, u, net->upper), down = fitRigid(m, u, net->lower);
    EXPECT_GT(std::sqrt((up.residual + down.residual) / (up.norm + down.norm)), 0.25) << "mode " << i;
  }
  EXPECT_GT(report->modal.eigenvalues[4], 10.0 * report->modal.eigenvalues[2]);
}

TEST_F(HemispheresTest, TopScoredVirtualEdgesLieOppositeTheJoiningCurve) {
  const RodModel& m = *report->model;
  ASSERT_FALSE(report->weakSpots.empty());
  EXPECT_GT(std::abs(longitudeOf(report->weakSpots.front().location)), 150.0);
  // Best score per 30-degree band of |longitude|: it falls off all the way to the joining curve.
  std::vector<double> band(6, 0.0);
  for (std::size_t e = 0; e < report->virtualEdges.size(); ++e) {
    const int b = std::min(5, static_cast<int>(std::abs(longitudeOf(midpoint(m, report->virtualEdges[e]))) / 30.0));
    band[b] = std::max(band[b], report->scores.edge[e]);
  }
  for (int b = 0; b < 5; ++b) EXPECT_LT(band[b], band[b + 1]) << "band " << b;
  EXPECT_LT(band[0], 0.25 * report->scores.peak);  // at the joining curve itself
  // The weak spot spans the gap: one end on each half, both on the rims (latitude +-12).
  const WeakSpot& w = report->weakSpots.front();
  const auto inHalf = [](const std::vector<int>& half, int c) { return std::find(half.begin(), half.end(), c) != half.end(); };
  EXPECT_TRUE((inHalf(net->upper, w.a.curve) && inHalf(net->lower, w.b.curve)) ||
              (inHalf(net->lower, w.a.curve) && inHalf(net->upper, w.b.curve)));
  for (const int node : {report->virtualEdges[w.edge].a, report->virtualEdges[w.edge].b})
    EXPECT_NEAR(std::abs(std::asin(m.nodes()[node].rest.normalized().z())) * 180.0 / M_PI, 12.0, 0.5);
}

TEST_F(HemispheresTest, PaperScalingFindsTheSameWeakSpot) {
  const auto r = analyzeStability(net->input, hemisphereOptions(ModeScaling::UnitDisplacement),
                                  sphereDistances({0, 0, 0}, net->radius));
  ASSERT_TRUE(r && !r->weakSpots.empty());
  EXPECT_GT(std::abs(longitudeOf(r->weakSpots.front().location)), 150.0);
}

TEST_F(HemispheresTest, AddingTheSuggestedConnectionLowersThePeakScore) {
  const WeakSpot& w = report->weakSpots.front();
  RodNetworkInput after = net->input;
  after.junctions.push_back({{w.a, w.b}});
  const auto r = analyzeStability(after, hemisphereOptions(), sphereDistances({0, 0, 0}, net->radius));
  ASSERT_TRUE(r);
  // Two connections make a hinge where one made a ball joint: the weakest mode is far stiffer
  // and the worst relative deformation at equal energy drops accordingly.
  EXPECT_GT(r->modal.eigenvalues[0], 5.0 * report->modal.eigenvalues[0]);
  EXPECT_LT(r->scores.peak, 0.5 * report->scores.peak);
  EXPECT_LT(r->scores.mean, report->scores.mean);
  const StabilitySummary before = summarize(report->scores, 10, report->scores.peak);
  const StabilitySummary now = summarize(r->scores, 10, report->scores.peak);
  EXPECT_EQ(now.histogram.back(), 0);  // nothing left in the top tenth of the old range
  EXPECT_GT(before.histogram.back(), 0);
}

TEST(VirtualEdges, LinkDifferentCurvesAndFarApartPartsOfOneCurve) {
  VirtualEdgeOptions o;
  o.radius = 3.5;
  const RodModelOptions mo{.segmentLength = 1.0, .fuseContacts = false};
  const auto count = [&](const RodNetworkInput& in, bool sameCurve) {
    const RodModel m = RodModel::build(in, mo);
    const auto edges = findVirtualEdges(m, o);
    int n = 0;
    for (const VirtualEdge& e : *edges) {
      EXPECT_LE(e.length, 3.5);
      EXPECT_GE(e.geodesic, e.length);
      const bool same = m.nodes()[e.a].site.curve == m.nodes()[e.b].site.curve;
      if (same) {
        EXPECT_GE(m.arcDistance(e.a, e.b), 3.0 * e.length);
      }
      n += same == sameCurve;
    }
    return n;
  };
  RodNetworkInput lines;  // two rods 3 mm apart, joined at one end
  lines.rodRadius = 0.2;
  lines.curves.push_back(straightLine({0, 0, 0}, {20, 0, 0}, 21));
  lines.curves.push_back(straightLine({0, 3, 0}, {20, 3, 0}, 21));
  lines.junctions.push_back({{{0, 0.0}, {1, 0.0}}});
  EXPECT_GT(count(lines, false), 20);
  EXPECT_EQ(count(lines, true), 0);
  RodNetworkInput loop;  // a small loop: across it is within the curve, not between curves
  loop.rodRadius = 0.2;
  loop.curves.push_back(circle({0, 0, 0}, {0, 0, 1}, 1.5, 40));
  EXPECT_EQ(count(loop, true), 0);
  RodNetworkInput spiral;  // neighbouring turns 2 mm apart
  spiral.rodRadius = 0.2;
  spiral.curves.emplace_back();
  for (int i = 0; i <= 400; ++i) {
    const double a = 6.0 * M_PI * i / 400.0, rr = 3.0 + 2.0 * a / (2.0 * M_PI);
    spiral.curves[0].points.push_back({rr * std::cos(a), rr * std::sin(a), 0});
  }
  EXPECT_GT(count(spiral, true), 20);
}

TEST(VirtualEdges, GeodesicsComeFromTheCallbackAndNeverUndercutTheChord) {
  Hemispheres h = twoHemispheres();
  const RodModel m = RodModel::build(h.input, RodModelOptions{.segmentLength = 4.0});
  VirtualEdgeOptions o;
  o.radius = 20.0;
  const auto sphere = findVirtualEdges(m, o, sphereDistances({0, 0, 0}, h.radius));
  ASSERT_TRUE(sphere);
  for (const VirtualEdge& e : *sphere) {
    const Eigen::Vector3d a = m.nodes()[e.a].rest.normalized(), b = m.nodes()[e.b].rest.normalized();
    EXPECT_NEAR(e.geodesic, std::max(e.length, h.radius * std::acos(std::clamp(a.dot(b), -1.0, 1.0))), 1e-9);
  }
  // An approximate geodesic shorter than the chord is raised to it; bad values are refused.
  const auto shortOnes = findVirtualEdges(m, o, perSource([](const GeodesicEnd&, std::span<const GeodesicEnd> t, std::span<double> out) {
    std::fill(out.begin(), out.begin() + static_cast<long>(t.size()), 1e-3);
  }));
  for (const VirtualEdge& e : *shortOnes) EXPECT_EQ(e.geodesic, e.length);
  EXPECT_THROW(findVirtualEdges(m, o, perSource([](const GeodesicEnd&, std::span<const GeodesicEnd>, std::span<double> out) {
                 std::fill(out.begin(), out.end(), std::nan(""));
               })),
               InputError);
  o.radius = 0.0;
  EXPECT_THROW(findVirtualEdges(m, o), InputError);
}

TEST(VirtualEdges, StrainRateIsEquation14) {
  const VirtualEdge e{0, 1, 5.0, 8.0};
  const std::vector<Eigen::Vector3d> rest{{0, 0, 0}, {3, 4, 0}};
  // Moving the ends apart along the edge by 1 (total) stretches it at rate 1 / l_gd.
  EXPECT_NEAR(strainRate(e, rest, {{-0.3, -0.4, 0}, {0.3, 0.4, 0}}), 1.0 / 8.0, 1e-15);
  // A sideways motion does not change the length to first order.
  EXPECT_NEAR(strainRate(e, rest, {{0, 0, 0}, {-4, 3, 0}}), 0.0, 1e-15);
  RodState s;
  s.positions = {{0, 0, 0}, {6, 8, 0}};
  EXPECT_NEAR(edgeStrain(e, s), 5.0 / 8.0, 1e-15);  // eq. (13)
}

TEST(VirtualEdges, CancellingStopsTheSearch) {
  Hemispheres h = twoHemispheres();
  const RodModel m = RodModel::build(h.input, RodModelOptions{.segmentLength = 2.0});
  VirtualEdgeOptions o;
  o.radius = 20.0;
  int geodesicCalls = 0;
  const GeodesicDistances counting = perSource([&](const GeodesicEnd& s, std::span<const GeodesicEnd> t, std::span<double> out) {
    ++geodesicCalls;
    for (std::size_t i = 0; i < t.size(); ++i) out[i] = (t[i].position - s.position).norm();
  });
  const auto r = findVirtualEdges(m, o, counting, [](double f) { return f < 0.2; });
  EXPECT_FALSE(r.has_value());
  EXPECT_LT(geodesicCalls, static_cast<int>(0.3 * m.nodes().size()));
}
