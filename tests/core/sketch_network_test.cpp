// The sketch as a network: weaving strokes into curves, adapting connected curves locally and
// globally, the flat iron and the dragger, and the sketch's file form.
#include "core/project/project.h"
#include "core/sketch/sketch_edit.h"
#include "core/sketch/sketch_weave.h"
#include "core/util/input_error.h"
#include "tests/core/sketch_test_support.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <cmath>
#include <nlohmann/json.hpp>

using namespace cw::core;
using ::testing::HasSubstr;
using cw::test::distanceToPolyline;
using cw::test::errorOf;

namespace {

std::vector<Eigen::Vector3d> line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int n = 60,
                                  const Eigen::Vector3d& wobble = Eigen::Vector3d::Zero()) {
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    out.push_back(a + s * (b - a) + std::sin(3.1 * s * 3.14159) * wobble);
  }
  return out;
}


/** A grid sketch: rows y = 0.25, 0.75 drawn first, then columns x = 0.2, 0.5, 0.8 woven into
 *  both (each column has two connection points), at slightly different heights. */
Sketch gridSketch() {
  StrokeOptions o;
  o.weaveDistance = 0.05;
  Sketch s;
  s = addStroke(s, line({0, 0.25, 0}, {1, 0.25, 0.02}, 60, {0, 0, 0.01}), o).sketch;
  s = addStroke(s, line({0, 0.75, 0.01}, {1, 0.75, 0}, 60, {0, 0, -0.01}), o).sketch;
  for (double x : {0.2, 0.5, 0.8}) s = addStroke(s, line({x, 0, 0.02}, {x + 0.03, 1, 0.01}), o).sketch;
  return s;
}

void expectConnected(const Sketch& s, double tolerance) {
  for (const SketchConnection& c : s.connections) EXPECT_LT(s.connectionGap(c), tolerance) << c.a << "-" << c.b;
}

}  // namespace

TEST(SketchWeave, aStrokeNearTwoCurvesInterpolatesTheirIntersectionPoints) {
  StrokeOptions o;
  o.weaveDistance = 0.05;
  Sketch s;
  s = addStroke(s, line({0.3, -0.5, 0}, {0.32, 0.5, 0}), o).sketch;
  s = addStroke(s, line({0.7, -0.5, 0.01}, {0.66, 0.5, -0.01}), o).sketch;
  ASSERT_TRUE(s.connections.empty());
  // Drawn above the two curves (0.03 off), with a wobble: within the weave distance of both.
  const auto stroke = line({0, 0.02, 0.03}, {1, -0.03, 0.03}, 80, {0, 0.01, 0});
  const StrokeResult r = addStroke(s, stroke, o);
  ASSERT_EQ(r.sketch.connections.size(), 2u);
  EXPECT_EQ(r.wovenInto, (std::vector<int>{0, 1}));
  const SketchCurve& woven = r.sketch.curves[2];
  for (const SketchConnection& c : r.sketch.connections) {
    EXPECT_EQ(c.a, 2);
    // The estimated intersection point lies on the existing curve, and the new curve passes through it.
    const Eigen::Vector3d x = r.sketch.curves[c.b].point(c.tb);
    EXPECT_LT((woven.point(c.ta) - x).norm(), 1e-9);
    EXPECT_LT(distanceToPolyline(stroke, x), o.weaveDistance);
  }
  // Elsewhere it stays near the stroke: within the weave distance plus the fit tolerance.
  const double length = arcLength(woven, 0, woven.parameterEnd());
  for (const Eigen::Vector3d& p : sampleCurve(woven, 20))
    EXPECT_LT(distanceToPolyline(stroke, p), o.weaveDistance + kStrokeFitTolerance * length);
  EXPECT_NO_THROW(validateSketch(r.sketch));
}

TEST(SketchWeave, aStrokeOfFewPointsIsWovenWhereItsSegmentsPassACurve) {
  StrokeOptions o;
  o.weaveDistance = 0.05;
  Sketch s = addStroke({}, line({0.5, -1, 0}, {0.5, 1, 0}), o).sketch;
  // Two points, each half a unit from the curve: only the segment between them passes it.
  const StrokeResult r = addStroke(s, {{0, 0.2, 0.01}, {1, 0.2, 0.01}}, o);
  ASSERT_EQ(r.sketch.connections.size(), 1u);
  expectConnected(r.sketch, 1e-9);
}

TEST(SketchWeave, aWeaveThatWouldFoldTheCurveBackIsRefused) {
  StrokeOptions o;
  o.weaveDistance = 0.3;
  Sketch s;
  s = addStroke(s, line({0.5, -1, 0}, {0.5, 1, 0}), o).sketch;
  s = addStroke(s, line({0.58, -1, 0.29}, {0.58, 1, 0.29}), o).sketch;
  const Sketch before = s;
  EXPECT_THAT(errorOf([&] { addStroke(s, line({0, 0, 0}, {1, 0, 0}), o); }), HasSubstr("fold it back on itself"));
  EXPECT_EQ(s, before);
}

TEST(SketchWeave, aStrokeThroughAJunctionJoinsEveryCurveThere) {
  StrokeOptions o;
  o.weaveDistance = 0.05;
  Sketch s;
  s = addStroke(s, line({0, 0.5, 0}, {1, 0.5, 0}), o).sketch;
  s = addStroke(s, line({0.5, 0, 0}, {0.5, 1, 0}), o).sketch;
  ASSERT_EQ(s.connections.size(), 1u);
  const StrokeResult r = addStroke(s, line({0.1, 0.1, 0.01}, {0.9, 0.9, 0.01}), o);
  EXPECT_EQ(r.wovenInto, (std::vector<int>{0, 1}));
  expectConnected(r.sketch, 1e-9);
}

TEST(SketchWeave, aLoopStartingOnACurveMeetsItOnceThere) {
  StrokeOptions o;
  o.weaveDistance = 0.05;
  Sketch s = addStroke({}, line({-1, 0, 0}, {1, 0, 0}), o).sketch;
  std::vector<Eigen::Vector3d> loop;
  for (int k = 0; k < 120; ++k) {  // starts and ends on the line, touching it nowhere else
    const double a = 2 * 3.14159265358979 * k / 120;
    loop.emplace_back(0.5 * std::sin(a), 0.5 - 0.5 * std::cos(a), 0.01);
  }
  loop.emplace_back(0.0, 0.0, 0.01);
  const StrokeResult r = addStroke(s, loop, o);
  ASSERT_TRUE(r.sketch.curves[1].closed);
  EXPECT_EQ(r.sketch.connections.size(), 1u);  // the loop touches the line once, at its start
  expectConnected(r.sketch, 1e-9);
}

TEST(SketchAdapt, aClosedPartnerAdaptsAcrossItsSeam) {
  StrokeOptions o;
  o.weaveDistance = 0.05;
  Sketch s;
  std::vector<Eigen::Vector3d> loop;
  for (int k = 0; k < 100; ++k) {
    const double a = 2 * 3.14159265358979 * k / 100;
    loop.emplace_back(0.5 * std::cos(a), 0.5 * std::sin(a), 0);
  }
  s = addStroke(s, loop, o).sketch;  // starts at (0.5, 0): the seam
  s = addStroke(s, line({0.5, -1, 0.01}, {0.5, 1, 0.01}), o).sketch;  // tangent to the loop at its seam
  ASSERT_EQ(s.connections.size(), 1u);
  const Sketch moved = moveCurve(s, 1, {0.05, 0, 0.1}, AdaptMode::Local);
  expectConnected(moved, 1e-9);
  const Eigen::Vector3d atSeam = moved.curves[0].point(0) - s.curves[0].point(0);
  EXPECT_GT(atSeam.norm(), 0.05);
  // With nothing else holding it, the loop keeps its shape: it moves nearly as a whole.
  const double half = s.curves[0].parameterEnd() / 2;
  EXPECT_LT((moved.curves[0].point(half) - s.curves[0].point(half) - atSeam).norm(), 0.1 * atSeam.norm());
}

TEST(SketchAdapt, localAdaptationMovesOnlyThePiecesUpToTheNextConnectionPoints) {
  const Sketch s = gridSketch();
  ASSERT_EQ(s.connections.size(), 6u);
  // Lift the lower row: the columns follow between their ends and the upper row, nothing else moves.
  std::vector<int> adapted;
  SketchCurve lifted = s.curves[0];
  for (Eigen::Vector3d& p : lifted.control) p.z() += 0.1;
  Sketch changed = s;
  changed.curves[0] = lifted;
  const Sketch after = adaptSketch(changed, {0}, AdaptMode::Local, &adapted);
  EXPECT_EQ(adapted, (std::vector<int>{2, 3, 4}));
  expectConnected(after, 1e-9);
  EXPECT_EQ(after.curves[1], s.curves[1]);  // the upper row is not a partner of the lower one
  for (int col : {2, 3, 4}) {
    const SketchCurve& a = after.curves[col];
    const SketchCurve& b = s.curves[col];
    const std::vector<double> ts = s.connectionParameters(col);  // lower row first, then upper
    ASSERT_EQ(ts.size(), 2u);
    for (double t = ts[1]; t <= b.parameterEnd(); t += 0.05) EXPECT_EQ(a.point(t), b.point(t)) << col << " t=" << t;
    EXPECT_LT((a.point(0) - b.point(0)).norm(), 1e-15);  // the free end stays put
    EXPECT_GT((a.point(ts[0]) - b.point(ts[0])).norm(), 0.09);
  }
}

TEST(SketchAdapt, globalAdaptationPropagatesAndKeepsEveryConnection) {
  const Sketch s = gridSketch();
  Sketch changed = s;
  for (Eigen::Vector3d& p : changed.curves[2].control) p.z() += 0.08;  // a column moves
  std::vector<int> adapted;
  const Sketch after = adaptSketch(changed, {2}, AdaptMode::Global, &adapted);
  expectConnected(after, 1e-9);
  EXPECT_EQ(adapted, (std::vector<int>{0, 1, 3, 4}));  // the rows, then the columns through them
  EXPECT_GT((after.curves[4].control[4] - s.curves[4].control[4]).norm(), 0);
  // Local mode keeps the other columns as they were.
  const Sketch local = adaptSketch(changed, {2}, AdaptMode::Local, &adapted);
  EXPECT_EQ(adapted, (std::vector<int>{0, 1}));
  EXPECT_EQ(local.curves[4], s.curves[4]);
  expectConnected(local, 1e-9);
}

TEST(SketchTools, theSmootherLowersTheBendingEnergyInsideItsIntervalOnly) {
  StrokeOptions o;
  Sketch s = addStroke({}, line({0, 0, 0}, {1, 0, 0}, 200, {0, 0.05, 0.02}), o).sketch;
  s.curves[0] = refinedCurve(refinedCurve(s.curves[0]));  // fine enough that the iron does not refine it
  const SketchCurve before = s.curves[0];
  const double mid = before.parameterEnd() / 2, h = 0.3 * before.parameterEnd();
  IronStep step{mid, h, 0.3};
  Sketch smoothed = s;
  for (int k = 0; k < 5; ++k) {
    step.strength = ironStrength(0.3, k);
    smoothed = ironCurve(smoothed, 0, step, AdaptMode::Local);
  }
  const SketchCurve& after = smoothed.curves[0];
  EXPECT_LT(bendingEnergy(after, mid - h, mid + h), 0.9 * bendingEnergy(before, mid - h, mid + h));
  for (double t = 0; t <= before.parameterEnd(); t += 0.02)
    if (t < mid - h || t > mid + h) {
      EXPECT_EQ(after.point(t), before.point(t)) << t;
    }
  step.strength = -0.3;
  const SketchCurve sharp = ironCurve(s, 0, step, AdaptMode::Local).curves[0];
  EXPECT_GT(bendingEnergy(sharp, mid - h, mid + h), bendingEnergy(before, mid - h, mid + h));
  EXPECT_LT(ironStrength(0.3, 10), ironStrength(0.3, 1));
  EXPECT_GT(ironHalfWidth(before, 1.0, 0.2, true), ironHalfWidth(before, 1.0, 0.05, true));
  EXPECT_THAT(errorOf([&] { ironCurve(s, 0, {mid, h, 0.9}, AdaptMode::Local); }), HasSubstr("strength"));
}

TEST(SketchTools, theIronWorksAcrossTheSeamOfALoop) {
  Sketch s;
  std::vector<Eigen::Vector3d> loop;
  for (int k = 0; k < 150; ++k) {
    const double a = 2 * 3.14159265358979 * k / 150;
    // A wavy loop, mirror-symmetric about its seam at a = 0.
    loop.emplace_back((1 + 0.15 * std::cos(7 * a)) * std::cos(a), (1 + 0.15 * std::cos(7 * a)) * std::sin(a), 0);
  }
  s = addStroke(s, loop, {}).sketch;
  const SketchCurve& c = s.curves[0];
  ASSERT_TRUE(c.closed);
  const double end = c.parameterEnd(), h = end / 6;
  const SketchCurve after = ironCurve(s, 0, {0.0, h, 0.4}, AdaptMode::Local).curves[0];  // centred on the seam
  ASSERT_EQ(after.count(), c.count());
  EXPECT_LT(bendingEnergy(after, -h, h), bendingEnergy(c, -h, h));
  for (double t = h + 0.01; t < end - h; t += 0.05) {
    EXPECT_EQ(after.point(t), c.point(t)) << t;
  }
  // Centred on control point 0's influence (its centre, t = -1, is end - 1 on the circle): it moves most.
  const SketchCurve around = ironCurve(s, 0, {end - 1, h, 0.4}, AdaptMode::Local).curves[0];
  EXPECT_GT((around.control[0] - c.control[0]).norm(), 0.5 * (around.control[1] - c.control[1]).norm());
  // Both sides of the seam smoothed alike (the loop is symmetric about it).
  EXPECT_NEAR((after.point(h / 2) - c.point(h / 2)).norm(), (after.point(-h / 2) - c.point(-h / 2)).norm(),
              0.3 * (after.point(h / 2) - c.point(h / 2)).norm() + 1e-12);
}

TEST(SketchTools, theSmootherKeepsConnectionPointsOnTheirPartners) {
  Sketch s = gridSketch();
  const SketchCurve& row = s.curves[0];
  IronStep step{row.parameterEnd() / 2, row.parameterEnd() / 2, 0.4};
  const Sketch after = ironCurve(s, 0, step, AdaptMode::Local);
  EXPECT_NE(after.curves[0], s.curves[0]);
  expectConnected(after, 1e-9);
}

TEST(SketchTools, theDraggerChangesOnlyItsIntervalWithAPeakOrADent) {
  Sketch s = addStroke({}, line({0, 0, 0}, {1, 0, 0}, 100, {0, 0.02, 0}), {}).sketch;
  s.curves[0] = refinedCurve(refinedCurve(refinedCurve(s.curves[0])));  // fine enough not to be refined again
  const SketchCurve& c = s.curves[0];
  const double end = c.parameterEnd();
  DragRequest r{0.25 * end, 0.75 * end, 0.5 * end, c.point(0.5 * end) + Eigen::Vector3d(0, 0, 0.2)};
  double first[2], second[2];
  for (auto influence : {DragInfluence::Narrow, DragInfluence::Wide}) {
    r.influence = influence;
    const SketchCurve d = dragCurve(s, 0, r, AdaptMode::Local).curves[0];
    ASSERT_EQ(d.count(), c.count());
    EXPECT_LT((d.point(r.grab) - r.target).norm(), 1e-9);
    // A bump, not a wave: every point moves towards the target's side.
    const Eigen::Vector3d up = (r.target - c.point(r.grab)).normalized();
    for (double t = r.t0; t <= r.t1; t += 0.05) EXPECT_GT((d.point(t) - c.point(t)).dot(up), -1e-3) << t;
    for (double t = 0; t <= end; t += 0.01)
      if (t < r.t0 || t > r.t1) {
        EXPECT_EQ(d.point(t), c.point(t)) << t;
      }
    SketchCurve delta = d;
    for (int i = 0; i < d.count(); ++i) delta.control[i] -= c.control[i];
    Eigen::MatrixXd p(d.count(), 3);
    for (int i = 0; i < d.count(); ++i) p.row(i) = delta.control[i].transpose();
    const int k = influence == DragInfluence::Narrow ? 0 : 1;
    first[k] = (p.transpose() * derivativeGram(d.count(), false, 1) * p).trace();
    second[k] = (p.transpose() * derivativeGram(d.count(), false, 2) * p).trace();
  }
  // Each influence minimises its own measure of change: the peak the first derivative's, the dent the second's.
  EXPECT_LT(first[0], first[1]);
  EXPECT_LT(second[1], second[0]);
  EXPECT_THAT(errorOf([&] { dragCurve(s, 0, {0.5, 0.2, 0.3, {0, 0, 0}}, AdaptMode::Local); }),
              HasSubstr("between the two ends"));
}

TEST(SketchTools, moveCopyMirrorAndDeleteKeepTheNetworkConsistent) {
  const Sketch s = gridSketch();
  const Sketch moved = moveCurve(s, 1, {0, 0.05, 0.02}, AdaptMode::Local);
  expectConnected(moved, 1e-9);
  EXPECT_LT((moved.curves[1].point(1) - s.curves[1].point(1) - Eigen::Vector3d(0, 0.05, 0.02)).norm(), 1e-12);
  const Sketch copied = copyCurve(s, 3, {0.1, 0, 0});
  EXPECT_EQ(copied.curves.size(), 6u);
  EXPECT_EQ(copied.connections, s.connections);
  const Plane p = parsePlane("x=0.5");
  const Sketch mirrored = mirrorCurve(s, 2, p, true, AdaptMode::Local);
  EXPECT_EQ(mirrored.curves[5], mirroredCurve(s.curves[2], p));
  const Sketch removed = deleteCurve(s, 3);
  EXPECT_EQ(removed.curves.size(), 4u);
  EXPECT_EQ(removed.connections.size(), 4u);
  EXPECT_NO_THROW(validateSketch(removed));
  EXPECT_THAT(errorOf([&] { deleteCurve(s, 7); }), HasSubstr("has no curve 7"));
}

TEST(SketchFile, theSketchRoundTripsThroughAProjectAndBadSketchesAreRefused) {
  Project p;
  p.sketch = gridSketch();
  const std::string text = projectToJson(p);
  EXPECT_EQ(projectFromJson(text).sketch, p.sketch);
  nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["version"], 2);
  const auto refused = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json k = j;
    edit(k);
    return errorOf([&] { projectFromJson(k.dump()); });
  };
  EXPECT_THAT(refused([](auto& k) { k["sketch"]["connections"][0]["b"] = 9; }), HasSubstr("does not exist"));
  EXPECT_THAT(refused([](auto& k) { k["sketch"]["connections"][0]["tb"] = -1; }), HasSubstr("outside curve"));
  EXPECT_THAT(refused([](auto& k) { k["sketch"]["connections"][0]["tb"] = 0.0; }), HasSubstr("apart there"));
  EXPECT_THAT(refused([](auto& k) { k["sketch"]["curves"][0]["control"][1] = {1, nullptr, 2}; }),
              HasSubstr("control[1]"));
  EXPECT_THAT(refused([](auto& k) { k["sketch"]["curves"][0]["control"] = {{0, 0, 0}}; }),
              HasSubstr("needs at least 4"));
  // A version 1 file (no sketch) still opens.
  j.erase("sketch");
  j["version"] = 1;
  EXPECT_TRUE(projectFromJson(j.dump()).sketch.empty());
}
