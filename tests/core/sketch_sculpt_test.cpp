// Sculpting filled patches (seed paper 001_*, section 4.3) and bicubic spline patches: the
// smoother lowers the bending energy and keeps the boundary and its first ring, the sharpener
// raises it, the dragger moves only its disc; fitted splines keep the boundary within a stated
// tolerance; loops that cross themselves and patches that fold over are refused by name.
#include "core/sketch/patch_mesh.h"
#include "core/sketch/patch_spline_fit.h"
#include "core/sketch/patch_subdivision.h"
#include "core/sketch/sketch_patch.h"
#include "tests/core/sketch_shapes.h"
#include "tests/core/sketch_test_support.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>

using namespace cw::core;
using ::testing::HasSubstr;
using cw::test::errorOf;
using cw::test::segment;

namespace {

/** Straight pieces between consecutive points, joined at the corners: one closed loop. */
Sketch polygonSketch(const std::vector<Eigen::Vector3d>& corners) {
  Sketch s;
  const int n = static_cast<int>(corners.size());
  for (int i = 0; i < n; ++i) s.curves.push_back(segment(corners[static_cast<std::size_t>(i)], corners[static_cast<std::size_t>((i + 1) % n)]));
  for (int i = 0; i < n; ++i) s.connections.push_back({i, 1.0, (i + 1) % n, 0.0});
  return s;
}

SketchLoop loopOf(int n) {
  SketchLoop l;
  for (int i = 0; i < n; ++i) l.sides.push_back({i, 0.0, 1.0});
  return l;
}

/** The strip's first loop with sculpting steps. */
FilledSketch fillStripWith(const std::vector<SculptStep>& steps, PatchSurface surface = PatchSurface::Transfinite) {
  Sketch s = cw::test::strip();
  SketchLoop loop = findLoops(s).front();
  loop.sculpt = steps;
  loop.surface = surface;
  return fillLoops(s, {loop});
}

SculptStep smoothBy(double amount) { return {SculptStep::Kind::Smooth, amount}; }

SculptStep dragAt(const Eigen::Vector2d& at, const Eigen::Vector3d& offset, double radius) {
  SculptStep st;
  st.kind = SculptStep::Kind::Drag;
  st.at = at;
  st.offset = offset;
  st.radius = radius;
  return st;
}

}  // namespace

TEST(SketchSculpt, smoothingLowersTheBendingEnergyAndKeepsTheBoundaryAndItsFirstRing) {
  // A dent first, so there is something to smooth.
  const SculptStep dent = dragAt({0.1, 0}, {0, 0, 0.15}, 0.3);
  const FilledSketch dented = fillStripWith({dent});
  const FilledSketch half = fillStripWith({dent, smoothBy(0.5)});
  const FilledSketch full = fillStripWith({dent, smoothBy(1.0)});
  const FilledSketch sharp = fillStripWith({dent, smoothBy(-0.5)});
  const double e0 = gridBendingEnergy(dented.grids[0]), eHalf = gridBendingEnergy(half.grids[0]),
               eFull = gridBendingEnergy(full.grids[0]), eSharp = gridBendingEnergy(sharp.grids[0]);
  std::printf("patch bending energy: dented %.4g, smoothed halfway %.4g, fully %.4g, sharpened %.4g\n", e0, eHalf, eFull, eSharp);
  EXPECT_LT(eHalf, 0.6 * e0);
  // The faired patch is the energy's minimum along the way there: the energy is the parabola
  // E(s) = E(1) + (1 - s)^2 (E(0) - E(1)), lowest at s = 1 (sharpening climbs the other side).
  EXPECT_LT(eFull, eHalf);
  EXPECT_NEAR(eHalf - eFull, 0.25 * (e0 - eFull), 1e-9 * e0);
  EXPECT_NEAR(eSharp - eFull, 2.25 * (e0 - eFull), 1e-9 * e0);
  const PatchGrid &before = dented.grids[0], &after = full.grids[0];
  int moved = 0;
  for (std::size_t i = 0; i < before.points.size(); ++i) {
    if (before.ring[i] <= 1) EXPECT_EQ(before.points[i], after.points[i]) << i;  // bit for bit
    else moved += before.points[i] != after.points[i];
  }
  EXPECT_GT(moved, 10);
}

TEST(SketchSculpt, aSmoothedPlanarPatchStaysInItsPlane) {
  Sketch s = polygonSketch({{0, 0, 0.5}, {1, 0, 0.5}, {1.2, 1, 0.5}, {0, 0.8, 0.5}});
  SketchLoop loop = loopOf(4);
  loop.sculpt = {smoothBy(1.0), smoothBy(-1.0)};
  const FilledSketch f = fillLoops(s, {loop});
  // In the plane up to the rounding of the fairing's normal equations (condition about 1e6).
  for (int v = 0; v < f.mesh.vertexCount(); ++v) EXPECT_NEAR(f.mesh.vertices(v, 2), 0.5, 1e-9);
}

TEST(SketchSculpt, theDraggerMovesOnlyItsDiscAndItsCentreByTheOffset) {
  const Eigen::Vector3d offset(0.02, -0.01, 0.2);
  const FilledSketch plain = fillStripWith({});
  const FilledSketch dragged = fillStripWith({dragAt({0, 0}, offset, 0.25)});
  const PatchGrid &a = plain.grids[0], &b = dragged.grids[0];
  int inside = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    if (a.domain[i].norm() >= 0.25) EXPECT_EQ(a.points[i], b.points[i]) << i;
    else ++inside;
    if (a.domain[i].norm() < 1e-15) {
      EXPECT_LT((b.points[i] - a.points[i] - offset).norm(), 1e-15);
    }
  }
  EXPECT_GT(inside, 4);
}

TEST(SketchSculpt, aDragReachingTheBoundaryAndBadAmountsAreRefused) {
  Sketch s = cw::test::strip();
  s.patches = {findLoops(s).front()};
  s.patches[0].sculpt = {dragAt({0.3, 0}, {0, 0, 0.1}, 0.3)};  // the side lies 0.5 from the centre
  EXPECT_THAT(errorOf([&] { validateSketch(s); }), HasSubstr("reaches the patch's boundary"));
  s.patches[0].sculpt = {smoothBy(0)};
  EXPECT_THAT(errorOf([&] { validateSketch(s); }), HasSubstr("[-1, 1] and not be 0"));
  s.patches[0].sculpt = {smoothBy(std::nan(""))};
  EXPECT_THAT(errorOf([&] { validateSketch(s); }), HasSubstr("patches[0].sculpt[0]"));
}

TEST(SketchSculpt, sculptingAndTheSurfaceKindSurviveTheFile) {
  Sketch s = cw::test::strip();
  s.patches = findLoops(s);
  s.patches[0].sculpt = {dragAt({0.1, -0.05}, {0, 0.01, 0.1}, 0.2), smoothBy(-0.25)};
  s.patches[1].surface = PatchSurface::Bicubic;
  EXPECT_EQ(sketchFromJson(sketchToJson(s)), s);
  nlohmann::json j = sketchToJson(s);
  j["patches"][0]["sculpt"][0]["drag"]["radius"] = "wide";
  EXPECT_THAT(errorOf([&] { sketchFromJson(j); }), HasSubstr("project.sketch.patches[0].sculpt[0].drag.radius"));
  j = sketchToJson(s);
  j["patches"][1]["surface"] = "nurbs";
  EXPECT_THAT(errorOf([&] { sketchFromJson(j); }), HasSubstr("\"transfinite\", \"bicubic\" or \"subdivision\""));
}

TEST(SketchSpline, aBicubicPatchKeepsItsBoundaryWithinTheToleranceAndFitsTheSphere) {
  Sketch s = cw::test::sphereQuad();
  SketchLoop loop = findLoops(s).front();
  loop.surface = PatchSurface::Bicubic;
  const FilledSketch f = fillLoops(s, {loop});
  ASSERT_EQ(f.splines.size(), 1u);
  ASSERT_TRUE(f.splines[0].has_value());
  double worst = 0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      worst = std::max(worst, std::abs(f.splines[0]->point(i / 20.0 * f.splines[0]->endU(), j / 20.0 * f.splines[0]->endV()).norm() - 1));
  std::printf("bicubic spherical quad: boundary deviation %.3g of the size, largest distance from the sphere %.4f, %d x %d control points\n",
              f.fitDeviation / s.size(), worst, f.splines[0]->countU, f.splines[0]->countV);
  // Stated tolerance of a fitted patch: 1e-3 of the loop's size on its boundary.
  EXPECT_LT(f.fitDeviation, 1e-3 * s.size());
  EXPECT_LT(worst, 0.025);
  for (int v = 0; v < f.mesh.vertexCount(); ++v) EXPECT_LT(std::abs(f.mesh.vertices.row(v).norm() - 1), 0.025);
}

TEST(SketchSpline, aPlanarBicubicPatchHasItsControlPointsInThePlane) {
  Sketch s = polygonSketch({{0, 0, 0.5}, {1, 0, 0.5}, {1.2, 1, 0.5}, {0, 0.8, 0.5}});
  SketchLoop loop = loopOf(4);
  loop.surface = PatchSurface::Bicubic;
  const FilledSketch f = fillLoops(s, {loop});
  for (const Eigen::Vector3d& p : f.splines[0]->control) EXPECT_NEAR(p.z(), 0.5, 1e-12);
  EXPECT_LT(f.fitDeviation, 1e-3 * s.size());
  SketchLoop three = loopOf(3);
  three.surface = PatchSurface::Bicubic;
  const Sketch tri = polygonSketch({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  EXPECT_THAT(errorOf([&] { fillLoops(tri, {three}); }), HasSubstr("only a four-sided patch"));
}

TEST(SketchBadLoops, aLoopWhosePiecesCrossIsRefusedByName) {
  // A bow tie: the first and third pieces cross at the middle.
  const Sketch s = polygonSketch({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}});
  EXPECT_THAT(errorOf([&] { fillLoops(s, {loopOf(4)}); }), HasSubstr("loop 0: pieces 0 and 2 of the loop cross each other"));
}

TEST(SketchBadLoops, aPatchThatWouldFoldOverIsRefusedByName) {
  const Sketch s = polygonSketch({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  SketchLoop loop = loopOf(4);
  loop.sculpt = {dragAt({0, 0}, {0.6, 0, 0}, 0.3)};  // sideways, further than the disc is wide
  EXPECT_THAT(errorOf([&] { fillLoops(s, {loop}); }), HasSubstr("loop 0: the patch folds over"));
  loop.sculpt = {dragAt({0, 0}, {0, 0, 0.6}, 0.3)};  // upwards: a peak, no fold
  EXPECT_NO_THROW(fillLoops(s, {loop}));
}

TEST(SketchSculpt, aRayFindsThePatchAndTheDomainPointItMeets) {
  const Sketch s = cw::test::strip();
  const FilledSketch f = fillLoops(s, findLoops(s));
  for (std::size_t p = 0; p < f.grids.size(); ++p) {
    const PatchGrid& g = f.grids[p];
    const std::size_t v = g.points.size() - 1;  // the centre
    const auto hit = patchAt(f.grids, g.points[v] + Eigen::Vector3d(0, 0, 5), {0, 0, -1});
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->patch, static_cast<int>(p));
    EXPECT_LT((hit->domain - g.domain[v]).norm(), 1e-9);
    EXPECT_LT((hit->point - g.points[v]).norm(), 1e-9);
  }
  EXPECT_FALSE(patchAt(f.grids, {5, 5, 5}, {0, 0, -1}));
}

TEST(SketchSubdivision, theCageCoversTheDomainWithSharedEdgesAndOneCentre) {
  for (int n : {3, 4, 5}) {
    const SubdivisionCage cage = subdivisionCageFor(n, 3);
    EXPECT_EQ(static_cast<int>(cage.quads.size()), n * 9) << n;
    // Points: the centre, n spokes of 3 inner points, and n corner quads of 3 x 3 more.
    EXPECT_EQ(static_cast<int>(cage.points.size()), 1 + 3 * n + 9 * n) << n;
    std::map<std::pair<int, int>, int> edges;
    for (const auto& q : cage.quads)
      for (int k = 0; k < 4; ++k) ++edges[{std::min(q[k], q[(k + 1) % 4]), std::max(q[k], q[(k + 1) % 4])}];
    int boundary = 0;
    for (const auto& [e, uses] : edges) {
      EXPECT_LE(uses, 2);
      boundary += uses == 1;
    }
    EXPECT_EQ(boundary, n * 2 * 3) << n;  // each side: two corner quads of three spans
  }
}

TEST(SketchSubdivision, planarLoopsOfThreeFourAndFiveSidesFitTheirPlaneAndBoundary) {
  for (int n : {3, 4, 5}) {
    std::vector<Eigen::Vector3d> corners;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      corners.emplace_back(std::cos(a), 0.8 * std::sin(a), 0.3);
    }
    const Sketch s = polygonSketch(corners);
    SketchLoop loop = loopOf(n);
    loop.surface = PatchSurface::Subdivision;
    SketchLoop plain = loopOf(n);
    ASSERT_NO_THROW(fillLoops(s, {plain})) << n;
    const FilledSketch f = fillLoops(s, {loop});
    ASSERT_TRUE(f.cages[0].has_value());
    for (const Eigen::Vector3d& p : f.cages[0]->points) EXPECT_NEAR(p.z(), 0.3, 1e-9) << n;
    for (int v = 0; v < f.mesh.vertexCount(); ++v) EXPECT_NEAR(f.mesh.vertices(v, 2), 0.3, 1e-9) << n;
    std::printf("Catmull-Clark %d-sided planar patch: boundary deviation %.3g of the size, %zu control points\n", n,
                f.fitDeviation / s.size(), f.cages[0]->points.size());
    EXPECT_LT(f.fitDeviation, 1e-3 * s.size()) << n;  // the fitted patches' stated tolerance
  }
}

TEST(SketchSubdivision, aCatmullClarkSphericalQuadStaysCloseToTheSphere) {
  Sketch s = cw::test::sphereQuad();
  SketchLoop loop = findLoops(s).front();
  loop.surface = PatchSurface::Subdivision;
  loop.sculpt = {smoothBy(0.25)};
  s.patches = {loop};
  EXPECT_EQ(sketchFromJson(sketchToJson(s)), s);
  const FilledSketch f = fillLoops(s, s.patches);
  double worst = 0;
  for (int v = 0; v < f.mesh.vertexCount(); ++v) worst = std::max(worst, std::abs(f.mesh.vertices.row(v).norm() - 1));
  std::printf("Catmull-Clark spherical quad: boundary deviation %.3g of the size, largest distance from the sphere %.4f\n",
              f.fitDeviation / s.size(), worst);
  EXPECT_LT(f.fitDeviation, 1e-3 * s.size());
  EXPECT_LT(worst, 0.025);
}

TEST(SketchSubdivision, aCageAtItsDomainPlacesReproducesTheDomain) {
  // Catmull-Clark has linear precision on regular quads and stays close elsewhere: a cage
  // whose points sit at their own domain places has a limit close to the identity. A point
  // located in the wrong quad (an earlier bug: Newton's spurious root) lands far away.
  for (int n : {3, 4, 5}) {
    SubdivisionCage cage = subdivisionCageFor(n, 3);
    for (std::size_t i = 0; i < cage.points.size(); ++i) cage.points[i] = {cage.domain[i].x(), cage.domain[i].y(), 0};
    std::vector<Eigen::Vector2d> at;
    for (int k = 0; k < 200; ++k) {
      const double r = 0.25 * (k % 10) / 10.0 + 0.001, a = 0.731 * k;
      at.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    const std::vector<Eigen::Vector3d> limit = subdivisionLimit(cage, at);
    double worst = 0;
    for (std::size_t k = 0; k < at.size(); ++k) worst = std::max(worst, (limit[k].head<2>() - at[k]).norm());
    EXPECT_LT(worst, n == 4 ? 1e-12 : 0.02) << n;
  }
}
