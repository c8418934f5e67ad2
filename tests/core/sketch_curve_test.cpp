// The sketch's curves and strokes: the B-spline basis against finite differences and
// quadrature, exact refinement, stroke fitting (smoothing, corners, loops), symmetry, mirrors.
#include "core/sketch/sketch_weave.h"
#include "core/util/input_error.h"
#include "tests/core/sketch_test_support.h"

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <cmath>
#include <numbers>

using namespace cw::core;
using ::testing::HasSubstr;
using cw::test::distanceToPolyline;
using cw::test::errorOf;

namespace {

SketchCurve wavyCurve(bool closed, int count = 12) {
  SketchCurve c;
  c.closed = closed;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * std::numbers::pi * i / count;
    c.control.push_back(closed ? Eigen::Vector3d(std::cos(a), std::sin(a), 0.2 * std::sin(3 * a))
                               : Eigen::Vector3d(i * 0.1, 0.05 * std::sin(1.7 * i), 0.03 * std::cos(2.3 * i)));
  }
  return c;
}


}  // namespace

TEST(SketchCurve, basisIsAPartitionOfUnityWithDerivativesMatchingFiniteDifferences) {
  for (bool closed : {false, true}) {
    const SketchCurve c = wavyCurve(closed);
    for (double t = 0.013; t < c.parameterEnd() - 0.01; t += 0.37) {
      const BasisRow row = basisAt(c.count(), closed, t, 0);
      double sum = 0;
      for (double w : row.weight) sum += w;
      EXPECT_NEAR(sum, 1.0, 1e-14);
      const double h = 1e-6;
      const Eigen::Vector3d fd1 = (c.point(t + h) - c.point(t - h)) / (2 * h);
      const Eigen::Vector3d fd2 = (c.derivative(t + h, 1) - c.derivative(t - h, 1)) / (2 * h);
      EXPECT_LT((c.derivative(t, 1) - fd1).norm(), 1e-7 * (1 + fd1.norm())) << closed << " t=" << t;
      EXPECT_LT((c.derivative(t, 2) - fd2).norm(), 1e-6 * (1 + fd2.norm())) << closed << " t=" << t;
    }
  }
}

TEST(SketchCurve, openCurvesInterpolateTheirEndsAndClosedOnesWrap) {
  const SketchCurve open = wavyCurve(false);
  EXPECT_LT((open.point(0) - open.control.front()).norm(), 1e-15);
  EXPECT_LT((open.point(open.parameterEnd()) - open.control.back()).norm(), 1e-14);
  const SketchCurve closed = wavyCurve(true);
  EXPECT_LT((closed.point(0) - closed.point(closed.parameterEnd())).norm(), 1e-14);
  EXPECT_LT((closed.derivative(1e-9, 1) - closed.derivative(closed.parameterEnd() - 1e-9, 1)).norm(), 1e-7);
}

TEST(SketchCurve, gramMatricesEqualAFineQuadrature) {
  for (bool closed : {false, true})
    for (int order : {0, 1, 2}) {
      const int n = 9;
      const Eigen::MatrixXd g = derivativeGram(n, closed, order);
      Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, n);
      const int steps = 20000;
      const double end = closed ? n : n - 3, h = end / steps;
      for (int k = 0; k < steps; ++k) {  // midpoint rule
        const BasisRow row = basisAt(n, closed, (k + 0.5) * h, order);
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) q(row.index[a], row.index[b]) += h * row.weight[a] * row.weight[b];
      }
      EXPECT_LT((g - q).cwiseAbs().maxCoeff(), 1e-5 * q.cwiseAbs().maxCoeff()) << closed << " order " << order;
    }
}

TEST(SketchCurve, periodicGramMatricesHaveTheUniformBSplinesClosedFormValues) {
  // Integrals of products of uniform cubic B-splines (and derivatives) at offsets 0..3.
  const double expected[3][4] = {{151.0 / 315, 397.0 / 1680, 1.0 / 42, 1.0 / 5040},
                                 {2.0 / 3, -1.0 / 8, -1.0 / 5, -1.0 / 120},
                                 {8.0 / 3, -3.0 / 2, 0.0, 1.0 / 6}};
  const int n = 9;
  for (int order = 0; order < 3; ++order) {
    const Eigen::MatrixXd g = derivativeGram(n, true, order);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int d = std::min((i - j + n) % n, (j - i + n) % n);
        EXPECT_NEAR(g(i, j), d < 4 ? expected[order][d] : 0.0, 1e-13) << order << " " << i << " " << j;
      }
  }
}

TEST(SketchCurve, refinementKeepsTheCurveExactly) {
  for (bool closed : {false, true}) {
    const SketchCurve c = wavyCurve(closed);
    const SketchCurve f = refinedCurve(c);
    EXPECT_EQ(f.spans(), 2 * c.spans());
    for (double t = 0; t <= c.parameterEnd(); t += 0.05)
      EXPECT_LT((f.point(2 * t) - c.point(t)).norm(), 1e-12) << closed << " t=" << t;
  }
}

TEST(SketchStroke, aCircleStrokeClosesAndFitsWithFewControlPoints) {
  std::vector<Eigen::Vector3d> stroke;
  for (int k = 0; k <= 200; ++k) {
    const double a = 2 * std::numbers::pi * k / 200;
    stroke.emplace_back(std::cos(a), std::sin(a), 0.5);
  }
  const PreparedStroke s = prepareStroke(stroke, 0.05);
  ASSERT_TRUE(s.closed);
  EXPECT_TRUE(s.corners.empty());
  const StrokeFit fit = fitStroke(s);
  EXPECT_TRUE(fit.curve.closed);
  EXPECT_LE(fit.curve.count(), 20);
  EXPECT_LE(fit.deviation, kStrokeFitTolerance * s.length);
  for (double t = 0; t < fit.curve.parameterEnd(); t += 0.1) {
    const Eigen::Vector3d p = fit.curve.point(t);
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, kStrokeFitTolerance * s.length);
    EXPECT_NEAR(p.z(), 0.5, 1e-9);
  }
}

TEST(SketchStroke, jitterIsSmoothedAway) {
  // A straight stroke with pointer jitter: the curve lies nearer the line than the stroke.
  std::vector<Eigen::Vector3d> stroke;
  std::uint64_t state = 12345;
  for (int k = 0; k <= 300; ++k) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double noise = static_cast<double>(state >> 11) / 9007199254740992.0 * 2 - 1;
    stroke.emplace_back(k / 300.0, 0.002 * noise, 0);
  }
  const StrokeFit fit = fitStroke(prepareStroke(stroke, 0));
  double strokeRms = 0, curveRms = 0;
  for (const Eigen::Vector3d& p : stroke) strokeRms += p.y() * p.y();
  const std::vector<Eigen::Vector3d> samples = sampleCurve(fit.curve, 20);
  for (const Eigen::Vector3d& p : samples) curveRms += p.y() * p.y();
  strokeRms = std::sqrt(strokeRms / stroke.size());
  curveRms = std::sqrt(curveRms / samples.size());
  EXPECT_LT(curveRms, 0.3 * strokeRms);
  EXPECT_LE(fit.curve.count(), 12);  // the jitter does not buy control points (unfiltered it took 123)
}

TEST(SketchStroke, cornersAreKeptAsJoinedPieces) {
  std::vector<Eigen::Vector3d> stroke;
  for (int k = 0; k <= 100; ++k) stroke.emplace_back(k / 100.0, 0, 0);
  for (int k = 1; k <= 100; ++k) stroke.emplace_back(1, k / 100.0, 0.3 * k / 100.0);
  const PreparedStroke s = prepareStroke(stroke, 0);
  ASSERT_EQ(s.corners.size(), 1u);
  EXPECT_NEAR(s.corners[0], 1 / (1 + std::sqrt(1.09)), 0.005);  // at (1, 0, 0), by arc length
  const StrokeResult r = addStroke({}, stroke, {});
  ASSERT_EQ(r.sketch.curves.size(), 2u);
  ASSERT_EQ(r.sketch.connections.size(), 1u);
  const SketchCurve& a = r.sketch.curves[0];
  const SketchCurve& b = r.sketch.curves[1];
  EXPECT_LT((a.point(a.parameterEnd()) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((b.point(0) - a.point(a.parameterEnd())).norm(), 1e-12);
  EXPECT_LT((a.point(0) - stroke.front()).norm(), 1e-12);  // open curves start and end with the stroke
  EXPECT_LT((b.point(b.parameterEnd()) - stroke.back()).norm(), 1e-12);
  // The corner stays sharp: the two pieces' end tangents are the legs' directions.
  EXPECT_GT(a.derivative(a.parameterEnd(), 1).normalized().dot(Eigen::Vector3d(1, 0, 0)), 0.999);
  EXPECT_GT(b.derivative(0, 1).normalized().dot(Eigen::Vector3d(0, 1, 0.3).normalized()), 0.999);
  // A closed square becomes four pieces joined in a ring.
  std::vector<Eigen::Vector3d> square;
  const Eigen::Vector3d corners[] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 50; ++k) square.push_back(corners[side] + (corners[(side + 1) % 4] - corners[side]) * (k / 50.0));
  square.push_back(corners[0]);
  const StrokeResult sq = addStroke({}, square, {});
  EXPECT_EQ(sq.sketch.curves.size(), 4u);
  EXPECT_EQ(sq.sketch.connections.size(), 4u);
  EXPECT_NO_THROW(validateSketch(sq.sketch));
}

TEST(SketchStroke, aTwoPointStrokeIsAStraightCurveWithTheFewestControlPoints) {
  const StrokeResult r = addStroke({}, {{0, 0, 0}, {1, 2, 3}}, {});
  ASSERT_EQ(r.sketch.curves.size(), 1u);
  const SketchCurve& c = r.sketch.curves[0];
  EXPECT_EQ(c.count(), kMinOpenControlPoints);
  for (double t = 0; t <= c.parameterEnd(); t += 0.1)
    EXPECT_LT(c.point(t).cross(Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);  // on the line
  EXPECT_LT((c.point(c.parameterEnd()) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(SketchStroke, badStrokesAreRefusedByName) {
  EXPECT_THAT(errorOf([] { prepareStroke({{0, 0, 0}}, 0); }), HasSubstr("two distinct points"));
  EXPECT_THAT(errorOf([] { prepareStroke({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, 0); }), HasSubstr("two distinct points"));
  EXPECT_THAT(errorOf([] { prepareStroke({{0, 0, 0}, {1, std::nan(""), 0}}, 0); }),
              HasSubstr("stroke point 1 has a non-finite coordinate"));
  EXPECT_THAT(errorOf([] { parseStroke("[[0,0,0],[1,2]]"); }), HasSubstr("point 1 must be three finite numbers"));
  EXPECT_THAT(errorOf([] { parseStroke("{\"pts\": []}"); }), HasSubstr("\"points\""));
  EXPECT_THAT(errorOf([] { parsePlane("x=nan"); }), HasSubstr("plane 'x=nan'"));
  EXPECT_THAT(errorOf([] { parsePlane("0,0,0,1"); }), HasSubstr("degenerate plane"));
  EXPECT_THAT(errorOf([] { parsePlane("w=1"); }), HasSubstr("expected x=VALUE"));
  EXPECT_THAT(errorOf([] { makePlane({0, 0, 0}, {0, 0, 0}); }), HasSubstr("degenerate plane"));
  const Plane p = parsePlane("0,2,0,3");
  EXPECT_NEAR(p.signedDistance({5, 1.5, 7}), 0.0, 1e-15);
  EXPECT_EQ(parsePlane("z=-1.5").offset, -1.5);
}

TEST(SketchSymmetry, aStrokeAcrossThePlaneBecomesExactlySymmetric) {
  // Drawn unevenly: the left half longer and lower than the right.
  std::vector<Eigen::Vector3d> stroke;
  for (int k = 0; k <= 120; ++k) {
    const double x = -1.3 + 2.2 * k / 120.0;
    stroke.emplace_back(x, 0.4 * std::sin(2 * x) + 0.2 * x * x, 0.1 * x);
  }
  StrokeOptions o;
  o.symmetry = parsePlane("x=0");
  const StrokeResult r = addStroke({}, stroke, o);
  const SketchCurve& c = r.sketch.curves.at(0);
  const Plane& plane = *o.symmetry;
  const int n = c.count();
  for (int i = 0; i < n; ++i) EXPECT_LT((plane.reflect(c.control[i]) - c.control[n - 1 - i]).norm(), 1e-12);
  for (double t = 0; t <= c.parameterEnd(); t += 0.1)
    EXPECT_LT((plane.reflect(c.point(t)) - c.point(c.parameterEnd() - t)).norm(), 1e-12);
  // The average of the halves: its ends are the means of the stroke's end and the mirror of the other.
  EXPECT_NEAR(c.control.front().x(), -0.5 * (1.3 + 0.9), 0.01);
}

TEST(SketchSymmetry, aClosedStrokeAcrossThePlaneBecomesASymmetricLoop) {
  std::vector<Eigen::Vector3d> stroke;
  for (int k = 0; k < 160; ++k) {
    const double a = 2 * std::numbers::pi * k / 160;
    stroke.emplace_back(0.2 + std::cos(a), 0.7 * std::sin(a) + 0.1 * std::cos(2 * a), 0);
  }
  StrokeOptions o;
  o.symmetry = parsePlane("x=0.2");
  o.weaveDistance = 0.05;
  const StrokeResult r = addStroke({}, stroke, o);
  const SketchCurve& c = r.sketch.curves.at(0);
  ASSERT_TRUE(c.closed);
  for (double t = 0; t < c.parameterEnd(); t += 0.1)
    EXPECT_LT((o.symmetry->reflect(c.point(t)) - c.point(c.normalised(-t))).norm(), 1e-12) << t;
}

TEST(SketchSymmetry, twoSideStrokesBecomeExactMirrorImagesAndAStrokeNotCrossingIsRefused) {
  std::vector<Eigen::Vector3d> left, right;
  for (int k = 0; k <= 80; ++k) {
    const double s = k / 80.0;
    left.emplace_back(-0.5 - 0.1 * std::sin(3 * s), s, 0.2 * s * s);
    right.emplace_back(0.55 + 0.08 * std::sin(3 * (1 - s)), 1 - s, 0.18 * (1 - s) * (1 - s));  // drawn the other way
  }
  StrokeOptions o;
  o.symmetry = parsePlane("x=0");
  EXPECT_THAT(errorOf([&] { addStroke({}, left, o); }), HasSubstr("does not cross the plane of symmetry"));
  const StrokeResult r = addSymmetricPair({}, left, right, o);
  ASSERT_EQ(r.sketch.curves.size(), 2u);
  const SketchCurve& a = r.sketch.curves[0];
  const SketchCurve& b = r.sketch.curves[1];
  ASSERT_EQ(a.count(), b.count());
  for (int i = 0; i < a.count(); ++i) EXPECT_EQ(o.symmetry->reflect(a.control[i]), b.control[i]);
  EXPECT_NEAR(a.point(0).x(), -0.5 * (0.5 + 0.55), 0.01);  // the mean of the two strokes' x
}

TEST(SketchSymmetry, twoLoopsDrawnEitherWayRoundBecomeMirrorImages) {
  // Drawn in the same screen direction on both sides, from different starting points: once
  // mirrored, the second runs the other way round and must be turned and shifted to match.
  std::vector<Eigen::Vector3d> left, right;
  for (int k = 0; k < 90; ++k) {
    const double a = 2 * std::numbers::pi * k / 90;
    left.emplace_back(-1 + 0.3 * std::cos(a), 0.4 * std::sin(a), 0);
    right.emplace_back(1.02 + 0.3 * std::cos(a + 1.0), 0.41 * std::sin(a + 1.0), 0.01);
  }
  StrokeOptions o;
  o.symmetry = parsePlane("x=0");
  const StrokeResult r = addSymmetricPair({}, left, right, o);
  ASSERT_EQ(r.sketch.curves.size(), 2u);
  const SketchCurve& a = r.sketch.curves[0];
  ASSERT_TRUE(a.closed);
  for (double t = 0; t < a.parameterEnd(); t += 0.2) {  // the mean of two ellipses: an ellipse, not a collapsed loop
    const Eigen::Vector3d p = a.point(t);
    EXPECT_NEAR(std::pow((p.x() + 1.01) / 0.3, 2) + std::pow(p.y() / 0.405, 2), 1.0, 0.05) << t;
  }
  for (int i = 0; i < a.count(); ++i) EXPECT_EQ(o.symmetry->reflect(a.control[i]), r.sketch.curves[1].control[i]);
  EXPECT_THAT(errorOf([&] { addSymmetricPair({}, left, left, o); }), HasSubstr("either side of the plane"));
}

TEST(SketchSymmetry, mirroringTwiceIsTheIdentity) {
  const SketchCurve c = wavyCurve(false);
  const Plane p = makePlane({0.3, -1, 2}, {0.1, 0.2, -0.4});
  const SketchCurve back = mirroredCurve(mirroredCurve(c, p), p);
  for (int i = 0; i < c.count(); ++i) EXPECT_LT((back.control[i] - c.control[i]).norm(), 1e-12);
  const SketchCurve once = mirroredCurve(c, p);
  for (double t = 0; t <= c.parameterEnd(); t += 0.25) EXPECT_LT((p.reflect(c.point(t)) - once.point(t)).norm(), 1e-12);
}

TEST(SketchStroke, fittedCurvesStayNearTheStroke) {
  std::vector<Eigen::Vector3d> stroke;
  for (int k = 0; k <= 150; ++k) {
    const double s = k / 150.0;
    stroke.emplace_back(s, 0.3 * std::sin(5 * s), 0.1 * std::cos(7 * s));
  }
  const PreparedStroke s = prepareStroke(stroke, 0);
  const StrokeFit fit = fitStroke(s);
  // Within the tolerance of the jitter-filtered stroke, which a box filter of half width w
  // pulls in by about kappa w^2 / 6 where the curvature is kappa (here kappa < 9, w = 0.015).
  const double filterShift = 9 * 0.015 * 0.015 / 6;
  for (const Eigen::Vector3d& p : sampleCurve(fit.curve, 10))
    EXPECT_LT(distanceToPolyline(stroke, p), kStrokeFitTolerance * s.length + filterShift);
}
