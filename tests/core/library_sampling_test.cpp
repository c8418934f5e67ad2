// Splines and their sampling to a rest state: equal edges, correct wrap-around of closed
// curves, total turning of closed curves, constant curvature of a circle.
#include "core/library/curve_sampling.h"
#include "core/library/presets.h"
#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <numeric>

using namespace cw::core;
using Eigen::Vector2d;
using ::testing::HasSubstr;

namespace {

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

double maxDeviation(const std::vector<double>& v) {
  const double m = mean(v);
  double d = 0;
  for (double x : v) d = std::max(d, std::abs(x - m));
  return d;
}

double totalTurning(const RestState& r) {
  return std::accumulate(r.turningAngles.begin(), r.turningAngles.end(), 0.0);
}

LibraryCurve curve(std::vector<Vector2d> pts, bool closed, SplineType type) {
  LibraryCurve c;
  c.name = "test";
  c.closed = closed;
  c.spline = type;
  c.controlPoints = std::move(pts);
  return c;
}

}  // namespace

TEST(Spline, CatmullRomPassesThroughItsControlPoints) {
  const LibraryCurve c = makePreset("Heart");
  ASSERT_EQ(c.spline, SplineType::CatmullRom);
  const SplineShape s(c);
  ASSERT_EQ(s.segmentCount(), static_cast<int>(c.controlPoints.size()));
  for (std::size_t k = 0; k < c.controlPoints.size(); ++k)
    EXPECT_LT((s.point(static_cast<double>(k)) - c.controlPoints[k]).norm(), 1e-14);
}

TEST(Spline, UniformBSplineJointsAreTheTextbookAverages) {
  const LibraryCurve c = curve({{0, 0}, {3, 0}, {4, 2}, {1, 5}, {-1, 2}}, true, SplineType::BSpline);
  const SplineShape s(c);
  const auto& p = c.controlPoints;
  for (int k = 0; k < 5; ++k) {
    const Vector2d want = (p[(k + 4) % 5] + 4 * p[k] + p[(k + 1) % 5]) / 6;
    EXPECT_LT((s.point(k) - want).norm(), 1e-14) << k;
  }
  // Open: phantom end points make the curve start and end on the end control points.
  const LibraryCurve o = curve({{0, 0}, {3, 0}, {4, 2}, {1, 5}}, false, SplineType::BSpline);
  const SplineShape so(o);
  EXPECT_EQ(so.segmentCount(), 3);
  EXPECT_LT((so.point(0) - o.controlPoints.front()).norm(), 1e-14);
  EXPECT_LT((so.point(3) - o.controlPoints.back()).norm(), 1e-14);
}

TEST(Spline, BezierFormOfEachSegmentIsExact) {
  for (const auto& c : allPresets()) {
    const SplineShape s(c);
    for (int k = 0; k < s.segmentCount(); ++k) {
      const auto b = s.bezier(k);
      for (double u : {0.0, 0.25, 0.6, 1.0}) {
        const double v = 1 - u;
        const Vector2d bz = v * v * v * b[0] + 3 * v * v * u * b[1] + 3 * v * u * u * b[2] + u * u * u * b[3];
        EXPECT_LT((bz - s.point(k + u)).norm(), 1e-13) << c.name << " segment " << k;
      }
    }
  }
}

TEST(Sampling, EdgesAreEqualOnEveryPresetInBothSplineTypes) {
  for (LibraryCurve c : allPresets()) {
    for (SplineType type : {SplineType::CatmullRom, SplineType::BSpline}) {
      c.spline = type;
      for (int n : {c.sampleCount, 120}) {
        const RestState r = sampleRestState(c, n);
        ASSERT_EQ(r.vertexCount(), n) << c.name;
        EXPECT_LT(maxDeviation(r.edgeLengths), 1e-6 * mean(r.edgeLengths)) << c.name << " n=" << n;
        // The vertices are points of the spline, in order along it.
        const SplineShape s(c);
        for (int i = 0; i < n; ++i) {
          EXPECT_LT((s.point(r.parameters[i]) - r.points[i]).norm(), 1e-12) << c.name;
          if (i > 0) { EXPECT_GT(r.parameters[i], r.parameters[i - 1]) << c.name; }
        }
      }
    }
  }
}

TEST(Sampling, DefaultSampleCountGivesACircleThirtyNineVertices) {
  const LibraryCurve circle = makePreset("Circle");
  EXPECT_EQ(circle.sampleCount, 39);
  const RestState r = sampleRestState(circle);
  EXPECT_EQ(r.vertexCount(), 39);
  EXPECT_EQ(r.edgeLengths.size(), 39u);
  EXPECT_EQ(2 * r.vertexCount() + 1, 79);  // solver DOFs: (u, v) per vertex and the scale
}

TEST(Sampling, ClosedCurvesWrapAround) {
  const LibraryCurve c = makePreset("Teardrop");
  const RestState r = sampleRestState(c, 25);
  const SplineShape s(c);
  ASSERT_EQ(r.edgeLengths.size(), 25u);  // n edges: the last one closes the loop
  EXPECT_LT((r.points[0] - s.point(0)).norm(), 1e-14);
  // The first vertex is not repeated at the end; the closing edge is as long as the others.
  EXPECT_NEAR((r.points.back() - r.points.front()).norm(), r.edgeLengths.back(), 1e-14);
  EXPECT_NEAR(r.edgeLengths.back(), r.edgeLengths.front(), 1e-6 * r.edgeLengths.front());
  EXPECT_LT(r.parameters.back(), s.segmentCount());
  // Vertex 0's turning angle uses the closing edge.
  const Vector2d in = r.points[0] - r.points[24], out = r.points[1] - r.points[0];
  EXPECT_NEAR(r.turningAngles[0], std::atan2(in.x() * out.y() - in.y() * out.x(), in.dot(out)), 1e-15);
  EXPECT_NE(r.turningAngles[0], 0.0);

  // Open curves: n - 1 edges, ends on the end control points, no turning at the ends.
  const LibraryCurve w = makePreset("Wave");
  const RestState o = sampleRestState(w, 30);
  EXPECT_EQ(o.edgeLengths.size(), 29u);
  EXPECT_LT((o.points.front() - w.controlPoints.front()).norm(), 1e-14);
  EXPECT_LT((o.points.back() - w.controlPoints.back()).norm(), 1e-14);
  EXPECT_EQ(o.turningAngles.front(), 0.0);
  EXPECT_EQ(o.turningAngles.back(), 0.0);
}

TEST(Sampling, TotalTurningOfAClosedConvexCurveIsTwoPi) {
  for (const std::string name : {"Circle", "Ellipse"}) {
    const LibraryCurve c = makePreset(name);
    for (int n : {3, 39, 200}) {
      const RestState r = sampleRestState(c, n);
      EXPECT_NEAR(totalTurning(r), 2 * M_PI, 1e-9) << name << " n=" << n;
      for (double a : r.turningAngles) EXPECT_GT(a, 0.0) << name;  // convex, counter-clockwise
    }
  }
  // A clockwise convex curve turns by -2 pi.
  LibraryCurve cw = makePreset("Ellipse");
  std::reverse(cw.controlPoints.begin(), cw.controlPoints.end());
  EXPECT_NEAR(totalTurning(sampleRestState(cw)), -2 * M_PI, 1e-9);
}

TEST(Sampling, SampledExactCircleHasConstantCurvature) {
  // The sampler on an exact circle must give a regular polygon: every turning angle 2 pi / n.
  const double radius = 0.7;
  for (int n : {39, 57}) {
    const RestState r = sampleEqualEdges([&](double t) { return Vector2d(radius * std::cos(t), radius * std::sin(t)); },
                                         [&](double t) { return Vector2d(-radius * std::sin(t), radius * std::cos(t)); },
                                         2 * M_PI, 8, true, n);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(r.turningAngles[i], 2 * M_PI / n, 1e-12) << i;
      EXPECT_NEAR(r.edgeLengths[i], 2 * radius * std::sin(M_PI / n), 1e-12) << i;
      EXPECT_NEAR(r.points[i].norm(), radius, 1e-14);
    }
  }
}

TEST(Sampling, BSplineCircleCurvatureBecomesConstantAsItsPolygonRefines) {
  // A uniform cubic B-spline over a regular m-gon is not exactly round: its curvature ripples
  // with period 2 pi / m. The ripple of the sampled rest curvature must fall like 1 / m^2.
  auto ripple = [](int m) {
    std::vector<Vector2d> pts;
    for (int i = 0; i < m; ++i) pts.emplace_back(std::cos(2 * M_PI * i / m), std::sin(2 * M_PI * i / m));
    const RestState r = sampleRestState(curve(pts, true, SplineType::BSpline), 4 * m);
    std::vector<double> k;
    for (int i = 0; i < r.vertexCount(); ++i) k.push_back(r.turningAngles[i] / r.edgeLengths[i]);
    return maxDeviation(k) / mean(k);
  };
  const double r12 = ripple(12), r24 = ripple(24), r48 = ripple(48);
  EXPECT_NEAR(r12 / r24, 4.0, 0.4);
  EXPECT_NEAR(r24 / r48, 4.0, 0.4);
  EXPECT_LT(r48, 2e-3);
}

TEST(Sampling, EulerSpiralCurvatureGrowsAlongTheCurve) {
  // A clothoid's curvature is linear in arc length: with equal edges, so is the turning angle.
  // Left out: the last four segments, where the open B-spline's natural end (zero curvature at
  // its last point) bends the interpolated clothoid; its pull decays by 2 - sqrt(3) per segment.
  const LibraryCurve c = makePreset("Euler spiral");
  const RestState r = sampleRestState(c, 60);
  const double lastSegment = SplineShape(c).segmentCount() - 4;
  int checked = 0;
  for (int i = 2; i + 1 < r.vertexCount() && r.parameters[i] < lastSegment; ++i, ++checked)
    EXPECT_GT(r.turningAngles[i], r.turningAngles[i - 1]) << i;
  EXPECT_GT(checked, 45);
}

TEST(Sampling, CurvatureBinormalIsTwoTanHalfAngle) {
  const RestState r = sampleRestState(makePreset("Heart"));
  for (int i = 0; i < r.vertexCount(); ++i)
    EXPECT_DOUBLE_EQ(r.curvatureBinormal(i), 2 * std::tan(r.turningAngles[i] / 2));
}

TEST(Sampling, IncompleteOrDegenerateCurvesAreRefusedWithTheirName) {
  LibraryCurve c = curve({{0, 0}, {1, 0}}, true, SplineType::CatmullRom);
  c.name = "stub";
  try {
    sampleRestState(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("curve 'stub' needs at least 3 control points (closed), has 2"));
  }
  c.closed = false;
  c.controlPoints = {{1, 1}, {1, 1}, {1, 1}};
  try {
    sampleRestState(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("curve 'stub': the curve has zero length"));
  }
  c.controlPoints = {{0, 0}, {1, 0}};
  EXPECT_THROW(sampleRestState(c, 1), InputError);
}

TEST(Sampling, ALoopShorterThanAnEdgeIsRefusedSayingWhere) {
  // A small loop in the middle segment: 15 samples resolve it, 4 cannot follow it.
  LibraryCurve c = curve({{0, 0}, {1, 0}, {1.2, 0.2}, {1, 0.4}, {0.8, 0.2}, {1, 0}, {2, 0}}, false,
                         SplineType::CatmullRom);
  c.name = "looped";
  const RestState fine = sampleRestState(c, 15);
  EXPECT_LT(maxDeviation(fine.edgeLengths), 1e-6 * mean(fine.edgeLengths));
  try {
    sampleRestState(c, 4);
    FAIL() << "4 equal edges cannot follow the loop";
  } catch (const InputError& e) {
    // Where along the curve (the loop is found at parameter 1.9 of the 6 segments) and what to do.
    EXPECT_THAT(e.what(), HasSubstr("curve 'looped': it cannot be sampled as 4 equal steps: about 32% of the way along"));
    EXPECT_THAT(e.what(), HasSubstr("use fewer samples"));
  }
}

TEST(Presets, AllPresetsAreNormalisedAndSampleable) {
  ASSERT_EQ(presetNames().size(), 10u);
  for (const auto& c : allPresets()) {
    validateCurve(c);
    Vector2d lo = c.controlPoints[0], hi = lo;
    for (const auto& p : c.controlPoints) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    EXPECT_NEAR((hi - lo).maxCoeff(), 1.0, 1e-12) << c.name;
    EXPECT_LT(((hi + lo) / 2).norm(), 1e-12) << c.name;
    EXPECT_GT(sampleRestState(c).length(), 0.5) << c.name;
  }
  EXPECT_THROW(makePreset("Spirograph"), InputError);
}
