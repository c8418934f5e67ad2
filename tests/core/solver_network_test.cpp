#include "core/solver/curve_model.h"
#include "core/solver/network.h"
#include "core/solver/network_queries.h"
#include "core/util/input_error.h"

#include <cmath>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

using namespace cw::core;
using ::testing::HasSubstr;

namespace {

std::vector<Eigen::Vector2d> regularPolygon(int n, double radius) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(radius * std::cos(2 * M_PI * i / n), radius * std::sin(2 * M_PI * i / n));
  return p;
}

EmbeddedCurve curveOn(int face, const RestShape& rest) {
  EmbeddedCurve c;
  c.rest = rest;
  for (int i = 0; i < rest.vertexCount(); ++i) c.points.push_back({face, 0.1 + 0.01 * i / rest.vertexCount(), 0.2});
  return c;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(RestShape, ClosedPolygonHasEqualEdgesAndTheDiscreteCurvature) {
  const RestShape r = makeRestShape(regularPolygon(39, 2.0), true);
  ASSERT_EQ(r.vertexCount(), 39);
  ASSERT_EQ(r.edgeCount(), 39);
  const double edge = 2 * 2.0 * std::sin(M_PI / 39);
  for (double l : r.edgeLengths) EXPECT_NEAR(l, edge, 1e-14);
  // Turning angle 2 pi / n at every vertex: kappa = 2 tan(pi / n), positive (counter-clockwise).
  for (double k : r.curvatures) EXPECT_NEAR(k, 2 * std::tan(M_PI / 39), 1e-13);
  EXPECT_NEAR(r.length, 39 * edge, 1e-12);
  EXPECT_NEAR(r.voronoiLength(0), edge, 1e-14);
}

TEST(RestShape, OpenPolylineHasNoCurvatureAtItsEnds) {
  const RestShape r = makeRestShape({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, false);
  EXPECT_EQ(r.edgeCount(), 3);
  EXPECT_EQ(r.curvatures.front(), 0.0);
  EXPECT_EQ(r.curvatures.back(), 0.0);
  EXPECT_NEAR(r.curvatures[1], 2.0, 1e-14);  // a left quarter turn: 2 tan(pi / 4)
  EXPECT_NEAR(r.voronoiLength(0), 0.5, 1e-15);
  EXPECT_NEAR(r.voronoiLength(3), 0.5, 1e-15);
  // Clockwise turns are negative.
  EXPECT_NEAR(makeRestShape({{0, 0}, {1, 0}, {1, -1}}, false).curvatures[1], -2.0, 1e-14);
}

TEST(RestShape, LocatesCurveParametersOnEdges) {
  const RestShape r = makeRestShape({{0, 0}, {1, 0}, {1, 2}, {0, 2}}, true);  // length 6
  EXPECT_EQ(r.length, 6.0);
  CurveLocation l = locateOnCurve(r, 2.0);
  EXPECT_EQ(l.edge, 1);
  EXPECT_NEAR(l.weight, 0.5, 1e-15);
  l = locateOnCurve(r, 5.5);  // 1.5 along the closing edge (length 2) from vertex 3 to 0
  EXPECT_EQ(l.edge, 3);
  EXPECT_NEAR(l.weight, 0.75, 1e-15);
  l = locateOnCurve(r, 6.0);  // wraps to the start
  EXPECT_EQ(l.edge, 0);
  EXPECT_NEAR(l.weight, 0.0, 1e-15);
  const RestShape open = makeRestShape({{0, 0}, {1, 0}, {2, 0}}, false);
  l = locateOnCurve(open, 2.0);  // the far end of the last edge
  EXPECT_EQ(l.edge, 1);
  EXPECT_NEAR(l.weight, 1.0, 1e-15);
}

TEST(RestShape, RejectsBadPolylines) {
  EXPECT_THAT(errorOf([] { makeRestShape({{0, 0}, {1, 0}}, false); }), HasSubstr("at least 3 vertices"));
  EXPECT_THAT(errorOf([] { makeRestShape({{0, 0}, {1, 0}, {1, 0}, {2, 1}}, false); }), HasSubstr("edge 1"));
  EXPECT_THAT(errorOf([] { makeRestShape({{0, 0}, {1, 0}, {1, 1}, {0, 0}}, true); }),
              HasSubstr("must not repeat its first vertex"));
  EXPECT_THAT(errorOf([] { makeRestShape({{0, 0}, {NAN, 0}, {1, 1}}, false); }), HasSubstr("non-finite"));
  EXPECT_THAT(errorOf([] { makeRestShape({{0, 0}, {1, 0}, {0.5, 0}}, false); }), HasSubstr("turns back"));
}

TEST(Network, BadInputIsRefusedAndLeavesTheNetworkUnchanged) {
  Network net(10);
  const RestShape rest = makeRestShape(regularPolygon(8, 1.0), true);
  ASSERT_EQ(net.addCurve(curveOn(0, rest)), 0);
  ASSERT_EQ(net.addCurve(curveOn(1, rest)), 1);
  const Network before = net;

  EmbeddedCurve wrongCount = curveOn(0, rest);
  wrongCount.points.pop_back();
  EXPECT_THAT(errorOf([&] { net.addCurve(wrongCount); }), HasSubstr("7 surface points for 8"));
  EmbeddedCurve tooFew;
  tooFew.rest.curvatures = {0, 0};
  tooFew.rest.edgeLengths = {1};
  tooFew.rest.arcLength = {0, 1};
  tooFew.points = {{0, 0, 0}, {0, 0, 0}};
  EXPECT_THAT(errorOf([&] { net.addCurve(tooFew); }), HasSubstr("at least 3 vertices"));
  EmbeddedCurve zeroEdge = curveOn(0, rest);
  zeroEdge.rest.edgeLengths[3] = 0;
  EXPECT_THAT(errorOf([&] { net.addCurve(zeroEdge); }), HasSubstr("rest edge 3"));
  EmbeddedCurve offSurface = curveOn(0, rest);
  offSurface.points[2].face = 10;
  EXPECT_THAT(errorOf([&] { net.addCurve(offSurface); }), HasSubstr("face 10 is not a face"));
  offSurface.points[2] = {3, 0.7, 0.5};
  EXPECT_THAT(errorOf([&] { net.addCurve(offSurface); }), HasSubstr("outside triangle 3"));
  EmbeddedCurve badScale = curveOn(0, rest);
  badScale.scale = -1;
  EXPECT_THAT(errorOf([&] { net.addCurve(badScale); }), HasSubstr("scale"));

  NetworkParameters p;
  p.stiffness.bending = NAN;
  EXPECT_THAT(errorOf([&] { net.setParameters(p); }), HasSubstr("mu_bend"));
  p = {};
  p.stiffness.contact = -1;
  EXPECT_THAT(errorOf([&] { net.setParameters(p); }), HasSubstr("mu_c"));
  p = {};
  p.dMax = p.dMin();
  EXPECT_THAT(errorOf([&] { net.setParameters(p); }), HasSubstr("d_max"));

  Connection c{0, 0.5, 1, 0.5};
  c.tB = rest.length + 0.1;
  EXPECT_THAT(errorOf([&] { net.addConnection(c); }), HasSubstr("outside [0,"));
  c.tB = -0.1;
  EXPECT_THAT(errorOf([&] { net.addConnection(c); }), HasSubstr("outside [0,"));
  c = {0, 0.5, 0, 1.0};
  EXPECT_THAT(errorOf([&] { net.addConnection(c); }), HasSubstr("two different curves"));
  c = {0, 0.5, 2, 1.0};
  EXPECT_THAT(errorOf([&] { net.addConnection(c); }), HasSubstr("no curve 2"));
  c = {0, 0.5, 1, 1.0, 4.0};
  EXPECT_THAT(errorOf([&] { net.addConnection(c); }), HasSubstr("angle"));

  EXPECT_THAT(errorOf([&] { net.addPin({0, 3, {-1, 0, 0}}); }), HasSubstr("face -1"));
  EXPECT_THAT(errorOf([&] { net.addPin({0, 3, {2, 0.5, NAN}}); }), HasSubstr("outside triangle"));
  EXPECT_THAT(errorOf([&] { net.addPin({0, 8, {2, 0.5, 0.1}}); }), HasSubstr("no vertex 8"));
  EXPECT_THAT(errorOf([&] { net.setPulls({{1, 0.1, {0, 0, 0}}, {0, 99.0, {0, 0, 0}}}); }), HasSubstr("outside [0,"));
  EXPECT_THAT(errorOf([&] { net.setTargetScale(1, 0.0); }), HasSubstr("target scale"));
  EXPECT_THAT(errorOf([&] { net.setLocked(5, true); }), HasSubstr("no curve 5"));
  EXPECT_TRUE(net == before);
}

TEST(Network, PinsMoveTheirVertexAndHoldIt) {
  Network net(4);
  const RestShape rest = makeRestShape(regularPolygon(6, 1.0), true);
  net.addCurve(curveOn(0, rest));
  net.addPin({0, 2, {3, 0.25, 0.25}});
  EXPECT_EQ(net.curve(0).points[2], (SurfacePoint{3, 0.25, 0.25}));
  EXPECT_TRUE(net.isPinned(0, 2));
  EXPECT_THAT(errorOf([&] { net.addPin({0, 2, {1, 0.25, 0.25}}); }), HasSubstr("already pinned"));
  std::vector<SurfacePoint> moved = net.curve(0).points;
  moved[2] = {2, 0.1, 0.1};
  EXPECT_THAT(errorOf([&] { net.setCurveState(0, moved, 1.0); }), HasSubstr("pinned"));
}

TEST(Network, RemovingACurveRenumbersWhatRefersToLaterCurves) {
  Network net(4);
  const RestShape rest = makeRestShape(regularPolygon(6, 1.0), true);
  for (int i = 0; i < 3; ++i) net.addCurve(curveOn(i, rest));
  net.addConnection({0, 0.1, 1, 0.2});
  net.addConnection({1, 0.1, 2, 0.2});
  net.addPin({2, 0, {3, 0.1, 0.1}});
  net.setPulls({{2, 0.3, {1, 2, 3}}});
  net.setLocked(2, true);
  net.removeCurve(1);
  EXPECT_EQ(net.curveCount(), 2);
  EXPECT_TRUE(net.connections().empty());
  ASSERT_EQ(net.pins().size(), 1u);
  EXPECT_EQ(net.pins()[0].curve, 1);
  ASSERT_EQ(net.pulls().size(), 1u);
  EXPECT_EQ(net.pulls()[0].curve, 1);
  EXPECT_TRUE(net.isLocked(1));
  EXPECT_FALSE(net.isLocked(2));
}

TEST(Network, MovedCurvesAreTheOnesAStepChangedAndOnlyWhenNothingElseDid) {
  Network before(4);
  const RestShape rest = makeRestShape(regularPolygon(6, 1.0), true);
  for (int i = 0; i < 4; ++i) before.addCurve(curveOn(i, rest));
  before.addConnection({0, 0.1, 1, 0.2});
  EXPECT_EQ(movedCurves(before, before), std::vector<int>{});

  Network after = before;
  std::vector<SurfacePoint> points = after.curve(3).points;
  points[1].u += 0.01;
  after.setCurveState(3, points, 1.0);
  after.setCurveState(1, after.curve(1).points, 1.1);  // grown, not moved
  EXPECT_EQ(movedCurves(before, after), (std::vector<int>{1, 3}));

  // Anything but a curve's configuration: the whole network changed.
  Network connected = after;
  connected.addConnection({2, 0.1, 3, 0.2});
  EXPECT_FALSE(movedCurves(before, connected));
  Network locked = after;
  locked.setLocked(2, true);
  EXPECT_FALSE(movedCurves(before, locked));
  Network pinned = after;
  pinned.addPin({0, 2, pinned.curve(0).points[2]});
  EXPECT_FALSE(movedCurves(before, pinned));
  Network fewer = after;
  fewer.removeCurve(2);
  EXPECT_FALSE(movedCurves(before, fewer));
  Network reshaped = before;
  reshaped.removeCurve(3);
  reshaped.addCurve(curveOn(3, makeRestShape(regularPolygon(6, 1.5), true)));
  EXPECT_FALSE(movedCurves(before, reshaped));
  Network thicker = after;
  NetworkParameters p = thicker.parameters();
  p.rodRadius *= 2.0;
  thicker.setParameters(p);
  EXPECT_FALSE(movedCurves(before, thicker));
}
