// Slice Analogies (seed paper 002_*, section 4): the identity pair changes nothing, a smoothing
// pair smooths a wavy surface, a spike pair raises its spikes in the painted region, the
// orientation option keeps bumps out of a sphere, nothing moves beyond 3 r_c or outside the
// region, any thread count gives the same mesh, and bad requests are refused by name.
#include "core/analogy/library_analogy.h"
#include "core/analogy/slice_analogy.h"
#include "core/analogy/slice_deformation.h"
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_validation.h"
#include "core/library/svg_io.h"
#include "core/mesh/sample_meshes.h"
#include "tests/core/sketch_test_support.h"
#include "tests/test_paths.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <cmath>
#include <numbers>

using namespace cw::core;
using ::testing::HasSubstr;
using cw::test::errorOf;

namespace {

constexpr double kPi = std::numbers::pi;

const ControlMesh& sphere() {
  static const ControlMesh mesh = makeIcosphere(4);
  return mesh;
}

/** The unit sphere with `waves` radial waves of `amplitude` around the z axis. */
ControlMesh wavySphere(int waves, double amplitude) {
  ControlMesh m = makeIcosphere(5);
  for (int v = 0; v < m.vertexCount(); ++v) {
    const Eigen::Vector3d p = m.vertices.row(v);
    const double r = 1 + amplitude * std::sin(waves * std::atan2(p.y(), p.x())) * std::hypot(p.x(), p.y());
    m.vertices.row(v) = (r * p.normalized()).transpose();
  }
  return m;
}

Polyline2 line(int n, double length, const std::function<double(double)>& height) {
  Polyline2 out;
  for (int i = 0; i <= n; ++i) out.emplace_back(length * i / n, height(length * i / n));
  return out;
}

SliceFamily parallel(const Eigen::Vector3d& d, int count) {
  SliceFamily f;
  f.direction = d;
  f.count = count;
  return f;
}

/** Bumps of height 0.04 on the left of a straight line 2 long, one every 0.25. */
Polyline2 bumps(double side) {
  return line(400, 2, [side](double x) { return side * 0.04 * std::pow(std::sin(4 * kPi * x), 2); });
}

/** Each vertex's move along its normal: positive out of the sphere. */
std::vector<double> normalMoves(const SliceAnalogyResult& r) {
  const std::vector<Eigen::Vector3d> n = vertexNormals(r.refined);
  std::vector<double> out;
  for (int v = 0; v < r.refined.vertexCount(); ++v)
    out.push_back((r.deformed.vertices.row(v) - r.refined.vertices.row(v)).dot(n[static_cast<std::size_t>(v)].transpose()));
  return out;
}

}  // namespace

TEST(SliceAnalogy, theIdentityPairLeavesEverySliceAndTheMeshUnchanged) {
  const ControlMesh bunny = importMesh(cw::test::sampleFile("bunny.obj")).mesh;
  SliceAnalogyOptions o;
  o.level = 1;
  o.families = {parallel(Eigen::Vector3d::UnitX(), 12), parallel(Eigen::Vector3d::UnitY(), 12)};
  const Polyline2 a = bumps(1);
  const SliceAnalogyResult r = applySliceAnalogy(bunny, a, a, o);
  EXPECT_GT(r.slices, 24);
  EXPECT_EQ(r.moved, 0);
  ASSERT_EQ(r.deformed.vertexCount(), r.refined.vertexCount());
  EXPECT_LE((r.deformed.vertices - r.refined.vertices).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.deformed.faces, r.refined.faces);
  for (const SliceCurve& c : r.curves)
    for (std::size_t i = 0; i < c.before.size(); ++i) EXPECT_LE((c.after[i] - c.before[i]).norm(), 1e-12);
}

TEST(SliceAnalogy, aSmoothingPairSmoothsAWavySurface) {
  // Ten waves around the axis: wavelength 2 pi / 10 at the equator. The example: five such
  // waves and the same line straight, in the model's units.
  const ControlMesh wavy = wavySphere(10, 0.03);
  const Polyline2 a = line(500, kPi, [](double x) { return 0.03 * std::sin(10 * x); }), straight = line(500, kPi, [](double) { return 0.0; });
  SliceAnalogyOptions o;
  o.level = 0;  // the waves exactly as made: Loop refinement would flatten them
  o.families = {parallel(Eigen::Vector3d::UnitZ(), 15)};
  o.exampleLength = polylineLength(a);
  o.analogy.spacing = 0.04;
  const SliceAnalogyResult r = applySliceAnalogy(wavy, a, straight, o);
  // The filtered slice: the equator's turning energy at the analogy's spacing.
  const SliceCurve* equator = nullptr;
  for (const SliceCurve& c : r.curves)
    if (std::abs(c.before.front().z()) < 1e-9) equator = &c;
  ASSERT_NE(equator, nullptr);
  Polyline2 before, after;
  for (std::size_t i = 0; i < equator->before.size(); ++i) {
    before.emplace_back(equator->before[i].x(), equator->before[i].y());
    after.emplace_back(equator->after[i].x(), equator->after[i].y());
  }
  const double eb = turningEnergy(before), ea = turningEnergy(after);
  std::printf("the equator's slice: turning energy %.4g before, %.4g after the analogy (%.3f)\n", eb, ea, ea / eb);
  EXPECT_LT(ea, 0.4 * eb);
  // The surface: its waves near the equator, as the root mean square distance from the unit sphere.
  double before2 = 0, after2 = 0;
  int near = 0;
  for (int v = 0; v < r.refined.vertexCount(); ++v)
    if (std::abs(r.refined.vertices(v, 2)) < 0.05) {
      before2 += std::pow(r.refined.vertices.row(v).norm() - 1, 2);
      after2 += std::pow(r.deformed.vertices.row(v).norm() - 1, 2);
      ++near;
    }
  const double waveBefore = std::sqrt(before2 / near), waveAfter = std::sqrt(after2 / near);
  std::printf("the surface's waves near the equator (rms): %.4g before, %.4g after (%.3f)\n", waveBefore, waveAfter, waveAfter / waveBefore);
  EXPECT_LT(waveAfter, 0.5 * waveBefore);
  EXPECT_NO_THROW(validateControlMesh(r.deformed));
  // Every slice is closed, and its filtered curve closes too: no jump at the seam.
  for (const SliceCurve& c : r.curves) {
    ASSERT_TRUE(c.closed);
    EXPECT_LT(((c.after.back() - c.before.back()) - (c.after.front() - c.before.front())).norm(), 1e-12);
  }
}

TEST(SliceAnalogy, aSpikePairRaisesSpikesInThePaintedRegionOnly) {
  // As in the seed's figure 1: two orthogonal families of parallel planes over a painted cap.
  const auto [ca, caPrime] = makeAnalogyExample("Spikes");
  const auto [a, aPrime] = examplePolylines(ca, caPrime);
  std::vector<char> cap;
  for (int v = 0; v < sphere().vertexCount(); ++v) cap.push_back(sphere().vertices(v, 2) > 0.4);
  SliceAnalogyOptions o;
  o.level = 1;
  o.families = {parallel(Eigen::Vector3d::UnitX(), 11), parallel(Eigen::Vector3d::UnitY(), 11)};
  o.exampleLength = 0.5 * polylineLength(a);  // the spikes 0.25 apart and 0.1 high
  o.region = cap;
  const SliceAnalogyResult r = applySliceAnalogy(sphere(), a, aPrime, o);
  // The middle slice of the first family runs over the top: about 2 acos(0.4) / 0.25 spikes.
  const SliceCurve* middle = nullptr;
  for (const SliceCurve& c : r.curves)
    if (c.family == 0 && std::abs(c.before.front().x()) < 1e-9) middle = &c;
  ASSERT_NE(middle, nullptr);
  int spikes = 0;
  bool up = false;
  double length = 0;
  for (std::size_t i = 0; i < middle->before.size(); ++i) {
    const double rise = (middle->after[i] - middle->before[i]).dot(middle->before[i].normalized());
    if (!up && rise > 0.05) ++spikes;
    up = rise > 0.05;
    if (i > 0) length += (middle->before[i] - middle->before[i - 1]).norm();
  }
  std::printf("middle slice %.3f long: %d spikes (one every 0.25)\n", length, spikes);
  EXPECT_GE(spikes, static_cast<int>(std::floor(length / 0.25)) - 1);
  EXPECT_LE(spikes, static_cast<int>(std::ceil(length / 0.25)) + 1);
  // On the mesh: spikes out of the cap, nothing outside it.
  const std::vector<char> refinedCap = refineRegion(sphere(), cap, o.level);
  const std::vector<double> moves = normalMoves(r);
  int raised = 0;
  for (int v = 0; v < r.refined.vertexCount(); ++v) {
    if (!refinedCap[static_cast<std::size_t>(v)]) {
      EXPECT_EQ(r.deformed.vertices.row(v), r.refined.vertices.row(v));
    }
    raised += moves[static_cast<std::size_t>(v)] > 0.02;
  }
  std::printf("%d vertices raised by more than 0.02, the most %.4f\n", raised, *std::max_element(moves.begin(), moves.end()));
  EXPECT_GT(raised, 50);
  EXPECT_NO_THROW(validateControlMesh(r.deformed));
}

TEST(SliceAnalogy, keepingTheNormalSideNeverTurnsBumpsIntoDipsOnASphere) {
  SliceAnalogyOptions o;
  o.level = 1;
  o.families = {parallel(Eigen::Vector3d::UnitZ(), 8)};
  o.exampleLength = 2;
  const Polyline2 a = line(400, 2, [](double) { return 0.0; });
  int dipsWithout = 0;
  for (double side : {1.0, -1.0}) {  // the bumps on the example's left, then on its right
    o.analogy.keepNormalSide = true;
    const SliceAnalogyResult kept = applySliceAnalogy(sphere(), a, bumps(side), o);
    const std::vector<double> moves = normalMoves(kept);
    const double worst = *std::min_element(moves.begin(), moves.end());
    EXPECT_GT(worst, -1e-3 * kept.largestMove) << "side " << side;
    EXPECT_GT(std::count_if(moves.begin(), moves.end(), [](double m) { return m > 0.01; }), 200);
    o.analogy.keepNormalSide = false;
    const std::vector<double> free = normalMoves(applySliceAnalogy(sphere(), a, bumps(side), o));
    dipsWithout += static_cast<int>(std::count_if(free.begin(), free.end(), [](double m) { return m < -0.01; }));
  }
  EXPECT_GT(dipsWithout, 200);  // without the option one of the two examples digs in
}

TEST(SliceAnalogy, nothingMovesBeyondThreeRadiiOrOutsideTheRegion) {
  SliceAnalogyOptions o;
  o.level = 1;
  o.families = {parallel(Eigen::Vector3d::UnitZ(), 1)};  // the plane z = 0
  o.radius = 0.05;
  o.exampleLength = 2;
  std::vector<char> half;
  for (int v = 0; v < sphere().vertexCount(); ++v) half.push_back(sphere().vertices(v, 0) > -0.2);
  o.region = half;
  const SliceAnalogyResult r = applySliceAnalogy(sphere(), line(400, 2, [](double) { return 0.0; }), bumps(1), o);
  const std::vector<char> refinedHalf = refineRegion(sphere(), half, o.level);
  int near = 0;
  for (int v = 0; v < r.refined.vertexCount(); ++v) {
    const bool moved = r.deformed.vertices.row(v) != r.refined.vertices.row(v);
    if (std::abs(r.refined.vertices(v, 2)) > kInfluenceRadii * o.radius || !refinedHalf[static_cast<std::size_t>(v)]) {
      EXPECT_FALSE(moved) << "vertex " << v;
    }
    near += moved;
  }
  EXPECT_GT(near, 100);
  EXPECT_EQ(r.deformed.faces, r.refined.faces);
  EXPECT_NO_THROW(validateControlMesh(r.deformed));  // still a valid 2-manifold
}

TEST(SliceAnalogy, anyThreadCountGivesTheSameMesh) {
  SliceAnalogyOptions o;
  o.level = 1;
  o.families = {parallel(Eigen::Vector3d::UnitX(), 6), parallel(Eigen::Vector3d::UnitZ(), 6)};
  o.exampleLength = 2;
  const Polyline2 a = line(400, 2, [](double) { return 0.0; });
  o.threads = 1;
  const SliceAnalogyResult one = applySliceAnalogy(sphere(), a, bumps(1), o);
  for (int threads : {2, 3, 8}) {
    o.threads = threads;
    EXPECT_EQ(applySliceAnalogy(sphere(), a, bumps(1), o).deformed.vertices, one.deformed.vertices) << threads;
  }
}

TEST(SliceAnalogy, badRequestsAreRefusedByName) {
  SliceAnalogyOptions o;
  o.families = {parallel(Eigen::Vector3d::UnitZ(), 4)};
  o.level = 0;
  const Polyline2 a = bumps(1), shorter(a.begin(), a.end() - 1);
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, shorter, o); }), HasSubstr("same number of points (401 and 400)"));
  SliceAnalogyOptions bad = o;
  bad.radius = -1;
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, a, bad); }), HasSubstr("radius of influence"));
  bad = o;
  bad.level = 5;
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, a, bad); }), HasSubstr("refinement level must be 0 to 4"));
  bad = o;
  bad.families.clear();
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, a, bad); }), HasSubstr("no slice family"));
  bad = o;
  bad.region = {1, 1};
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, a, bad); }), HasSubstr("2 vertex flags"));
  bad.region.assign(static_cast<std::size_t>(sphere().vertexCount()), 0);
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, a, bad); }), HasSubstr("the region is empty"));
  bad = o;
  bad.analogy.spacing = 0.5;
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, a, bad); }), HasSubstr("the example A has 3 samples; it needs at least 9"));
  bad = o;
  bad.exampleLength = 2;
  bad.analogy.spacing = 0.1;  // A: 21 samples; slices of a cap 0.62 across: at most 7
  bad.families = {parallel(Eigen::Vector3d::UnitX(), 5)};
  for (int v = 0; v < sphere().vertexCount(); ++v) bad.region.push_back(sphere().vertices(v, 2) > 0.95);
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, a, bad); }), HasSubstr("every slice is shorter than 2w + 1"));
  bad = o;
  bad.families[0].kind = SliceFamilyKind::Rotating;
  bad.families[0].count = 3;
  bad.families[0].centre = Eigen::Vector3d(9, 9, 0);  // three planes about this axis pass beside the sphere
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, a, bad); }), HasSubstr("misses the mesh"));
  Polyline2 nan = a;
  nan[3].y() = std::nan("");
  EXPECT_THAT(errorOf([&] { applySliceAnalogy(sphere(), a, nan, o); }), HasSubstr("A' has a point that is not finite"));
  EXPECT_THAT(errorOf([&] { makeAnalogyExample("Ridges"); }), HasSubstr("known are Smoothing, Spikes"));
}

TEST(SliceAnalogy, theShippedExampleFilesAreTheBuiltInPairs) {
  // Read back in the file's own frame, every point of each curve lies on the built-in curve,
  // and A and A' still have as many points (their correspondence).
  SvgImportOptions keepFrame;
  keepFrame.normalize = false;
  for (const std::string& name : analogyExampleNames()) {
    const auto [a, aPrime] = makeAnalogyExample(name);
    const auto [pa, pap] = examplePolylines(a, aPrime);
    const std::string stem = std::string(CURVEWORK_RESOURCES_DIR) + "/examples/" + (name == "Smoothing" ? "smoothing" : "spikes");
    const LibraryCurve fa = importSvg(stem + "-A.svg", keepFrame).front(), fap = importSvg(stem + "-A2.svg", keepFrame).front();
    EXPECT_EQ(fa.controlPoints.size(), fap.controlPoints.size()) << name;
    for (const auto& [file, built] : {std::pair{&fa, &pa}, std::pair{&fap, &pap}}) {
      std::vector<Eigen::Vector3d> poly;
      for (const Eigen::Vector2d& p : *built) poly.emplace_back(p.x(), p.y(), 0);
      double worst = 0;
      for (const Eigen::Vector2d& p : file->controlPoints)
        worst = std::max(worst, cw::test::distanceToPolyline(poly, Eigen::Vector3d(p.x(), p.y(), 0)));
      EXPECT_LT(worst, 1e-3) << name;
    }
  }
}
