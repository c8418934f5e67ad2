// Curve Analogies (seed paper 002_*, section 3): the identity analogy changes nothing, a
// smoothing pair smooths, a spike pair adds its spikes at its spacing, the orientation option
// keeps bumps on the normal side they had, and bad input is refused by name.
#include "core/analogy/curve_analogy.h"
#include "tests/core/sketch_test_support.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <cmath>
#include <functional>
#include <numbers>

using namespace cw::core;
using ::testing::HasSubstr;
using cw::test::errorOf;

namespace {

Polyline2 along(int n, const std::function<Eigen::Vector2d(double)>& f) {
  Polyline2 out;
  for (int i = 0; i <= n; ++i) out.push_back(f(static_cast<double>(i) / n));
  return out;
}

constexpr double kPi = std::numbers::pi;

AnalogyOptions spacedBy(double h) {
  AnalogyOptions o;
  o.spacing = h;
  return o;
}

/** A straight line of length 4 with a sine wave of 8 periods, amplitude `amp`. */
Polyline2 wavyLine(double amp, double phase = 0) {
  return along(400, [&](double u) { return Eigen::Vector2d(4 * u, amp * std::sin(16 * kPi * u + phase)); });
}

/** A straight line of length 4 with bumps of height 0.05 on its left, two per unit. */
Polyline2 bumpedLine() {
  Polyline2 line = wavyLine(0.0);
  for (Eigen::Vector2d& p : line) p.y() = 0.05 * std::pow(std::sin(2 * kPi * p.x()), 2);
  return line;
}

/** Most of the unit circle, counter-clockwise: its left is its inside. */
Polyline2 counterClockwiseCircle() {
  return along(400, [](double u) { return Eigen::Vector2d(std::cos(1.9 * kPi * u), std::sin(1.9 * kPi * u)); });
}

/** How many times the line rises above `threshold` off the x axis: its spikes. */
int countSpikes(const Polyline2& line, double threshold) {
  int spikes = 0;
  bool above = false;
  for (const Eigen::Vector2d& p : line) {
    if (!above && p.y() > threshold) ++spikes;
    above = p.y() > threshold;
  }
  return spikes;
}

}  // namespace

TEST(CurveAnalogy, theIdentityAnalogyLeavesTheTargetAsItIs) {
  const Polyline2 a = wavyLine(0.1);
  const Polyline2 b = along(300, [](double u) { return Eigen::Vector2d(std::cos(3 * u), std::sin(3 * u) + 0.05 * std::sin(40 * u)); });
  const AnalogyResult r = applyCurveAnalogy(a, a, b);
  ASSERT_EQ(r.filtered.size(), r.target.size());
  for (std::size_t i = 0; i < r.target.size(); ++i) EXPECT_LT((r.filtered[i] - r.target[i]).norm(), 1e-12);
}

TEST(CurveAnalogy, aSmoothingPairSmoothsAWavyTarget) {
  const Polyline2 a = wavyLine(0.08), aPrime = wavyLine(0.0);  // the waves taken out
  // The target: a gentle arc carrying the same waves, out of phase with the example's.
  const Polyline2 b = along(500, [](double u) {
    const double x = 5 * u;
    return Eigen::Vector2d(x, 0.3 * std::sin(kPi * u) + 0.08 * std::sin(4 * kPi * x + 1.0));
  });
  const AnalogyResult r = applyCurveAnalogy(a, aPrime, b, spacedBy(0.02));
  const double before = turningEnergy(r.target), after = turningEnergy(r.filtered);
  std::printf("smoothing pair: turning energy %.4g before, %.4g after (%.3f)\n", before, after, after / before);
  EXPECT_LT(after, 0.2 * before);
}

TEST(CurveAnalogy, aSpikePairAddsItsSpikesAtItsSpacing) {
  // A straight; A' the same with a sharp spike every 0.5 (8 of them over 4).
  const Polyline2 a = wavyLine(0.0);
  Polyline2 aPrime = a;
  for (Eigen::Vector2d& p : aPrime) {
    const double phase = std::fmod(p.x(), 0.5) / 0.5;  // 0 .. 1 within each period: spikes at 0.25, 0.75, ...
    p.y() = 0.2 * std::max(0.0, 1 - std::abs(phase - 0.5) / 0.1);
  }
  ASSERT_EQ(countSpikes(aPrime, 0.1), 8);
  const Polyline2 b = along(300, [](double u) { return Eigen::Vector2d(6 * u, 0); });  // 6 long: 12 periods
  AnalogyOptions o;
  o.spacing = 0.02;
  o.keepNormalSide = true;
  const AnalogyResult r = applyCurveAnalogy(a, aPrime, b, o);
  const int spikes = countSpikes(r.filtered, 0.1);
  std::printf("spike pair: %d spikes on a target 6 long (the example: one every 0.5)\n", spikes);
  EXPECT_GE(spikes, 11);
  EXPECT_LE(spikes, 13);
}

TEST(CurveAnalogy, keepingTheNormalSideMakesBumpsStayBumpsOnACircle) {
  // Bumps on the left (normal) side of a straight example; the target a counter-clockwise
  // circle, whose left side is its inside. Every displacement must point to the inside.
  const Polyline2 a = wavyLine(0.0), aPrime = bumpedLine(), b = counterClockwiseCircle();
  AnalogyOptions o;
  o.spacing = 0.02;
  o.keepNormalSide = true;
  const AnalogyResult r = applyCurveAnalogy(a, aPrime, b, o);
  double worst = 0;
  for (std::size_t i = 0; i < r.target.size(); ++i) {
    const Eigen::Vector2d inward = -r.target[i].normalized();
    worst = std::min(worst, (r.filtered[i] - r.target[i]).dot(inward));
  }
  EXPECT_GT(worst, -1e-9);
  double largest = 0;
  for (std::size_t i = 0; i < r.target.size(); ++i) largest = std::max(largest, (r.filtered[i] - r.target[i]).norm());
  EXPECT_GT(largest, 0.03);  // the bumps are there
}

TEST(CurveAnalogy, withTheNormalSideGivenBumpsStayOnItWhereTheyWouldTurnIntoDips) {
  // A counter-clockwise circle: its left is its inside, but its surface side is given as outwards.
  // Aligned by the tangents alone the example's bumps would point in (dips); kept on the
  // given side, every displacement points out.
  const Polyline2 a = wavyLine(0.0), aPrime = bumpedLine(), b = counterClockwiseCircle();
  AnalogyOptions o;
  o.spacing = 0.02;
  for (const Eigen::Vector2d& p : b) o.targetNormals.push_back(p.normalized());
  const auto sides = [&](const AnalogyResult& r, int& out, int& in) {
    out = in = 0;
    for (std::size_t i = 0; i < r.target.size(); ++i) {
      const double d = (r.filtered[i] - r.target[i]).dot(r.target[i].normalized());
      out += d > 1e-6;
      in += d < -1e-6;
    }
  };
  int out = 0, in = 0;
  sides(applyCurveAnalogy(a, aPrime, b, o), out, in);
  EXPECT_GT(in, 100);  // without the option: dips
  o.keepNormalSide = true;
  sides(applyCurveAnalogy(a, aPrime, b, o), out, in);
  EXPECT_EQ(in, 0);
  EXPECT_GT(out, 100);
  o.targetNormals.pop_back();
  EXPECT_THAT(errorOf([&] { applyCurveAnalogy(a, aPrime, b, o); }), HasSubstr("one per point of B (400 for 401)"));
}

TEST(CurveAnalogy, badInputIsRefusedByName) {
  const Polyline2 a = wavyLine(0.1), b = wavyLine(0.05);
  Polyline2 shorter(a.begin(), a.end() - 1);
  EXPECT_THAT(errorOf([&] { applyCurveAnalogy(a, shorter, b); }), HasSubstr("same number of points (401 and 400)"));
  Polyline2 tiny = along(3, [](double u) { return Eigen::Vector2d(0.01 * u, 0); });
  EXPECT_THAT(errorOf([&] { applyCurveAnalogy(a, a, tiny, spacedBy(0.01)); }), HasSubstr("at least 9 samples"));
  Polyline2 bad = b;
  bad[7].x() = std::nan("");
  EXPECT_THAT(errorOf([&] { applyCurveAnalogy(a, a, bad); }), HasSubstr("curve B has a point that is not finite"));
  EXPECT_THAT(errorOf([&] { applyCurveAnalogy(a, a, b, spacedBy(-1)); }), HasSubstr("spacing"));
  AnalogyOptions narrow;
  narrow.halfWidth = 0;
  EXPECT_THAT(errorOf([&] { applyCurveAnalogy(a, a, b, narrow); }), HasSubstr("half width"));
}

