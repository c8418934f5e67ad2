// The printable solid from swept curves: analytic shapes (torus, capped rod), hard cases
// (tight bends, curves crossing at one point, tubes overlapping along a stretch), and the
// Catmull-Rom resampling.
#include "core/fabrication/capsule_union.h"
#include "core/fabrication/solid_check.h"
#include "core/fabrication/space_curves.h"
#include "core/util/input_error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cw::core {
namespace {

using Eigen::Vector3d;

std::vector<Vector3d> circle(double radius, int n, const Vector3d& centre = Vector3d::Zero()) {
  std::vector<Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    p.push_back(centre + radius * Vector3d(std::cos(a), std::sin(a), 0));
  }
  return p;
}

std::vector<Vector3d> line(const Vector3d& a, const Vector3d& b, int n) {
  std::vector<Vector3d> p;
  for (int i = 0; i < n; ++i) p.push_back(a + (b - a) * i / (n - 1.0));
  return p;
}

SolidMesh solidOf(const std::vector<SpaceCurve>& curves, double voxel) {
  std::vector<Capsule> caps;
  for (int c = 0; c < static_cast<int>(curves.size()); ++c) appendCurveCapsules(curves[c], c, caps);
  VoxelMeshOptions o;
  o.voxelSize = voxel;
  auto m = meshCapsuleUnion(caps, o);
  EXPECT_TRUE(m.has_value());
  return m ? *m : SolidMesh{};
}

SpaceCurve swept(const std::vector<Vector3d>& points, bool closed, double r) {
  return {resampleCatmullRom(points, closed, r / 40), closed, r};
}

void expectPrintable(const SolidCheck& c, int components) {
  EXPECT_TRUE(c.manifold);
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.selfIntersecting);
  EXPECT_TRUE(c.outwardOriented);
  EXPECT_GT(c.volume, 0.0);
  EXPECT_EQ(c.components, components);
  EXPECT_EQ(c.problem(), "");
}

TEST(CatmullRom, InterpolatesItsPointsAndStaysWithinTheToleranceOfACircle) {
  const double R = 10.0, tol = 0.001;
  const auto pts = circle(R, 24);
  const auto dense = resampleCatmullRom(pts, true, tol);
  EXPECT_GT(dense.size(), pts.size());
  for (const Vector3d& p : pts) {  // every input point is a resampled point
    double best = INFINITY;
    for (const Vector3d& q : dense) best = std::min(best, (p - q).norm());
    EXPECT_LT(best, 1e-12);
  }
  // The spline through 24 points of a circle is within 1e-3 R of it, and every chord's midpoint
  // within the tolerance of the spline, hence within tol + 1e-3 R of the circle.
  for (std::size_t i = 0; i < dense.size(); ++i) {
    EXPECT_NEAR(dense[i].norm(), R, 1e-3 * R);
    const Vector3d mid = 0.5 * (dense[i] + dense[(i + 1) % dense.size()]);
    EXPECT_NEAR(mid.norm(), R, tol + 1e-3 * R);
  }
}

TEST(CatmullRom, OpenCurvesKeepTheirEndsAndStraightLinesNeedNoNewPoints) {
  const auto straight = resampleCatmullRom(line({0, 0, 0}, {5, 0, 0}, 6), false, 1e-3);
  EXPECT_EQ(straight.size(), 6u);
  const std::vector<Vector3d> bent{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 1, 0}};
  const auto dense = resampleCatmullRom(bent, false, 1e-4);
  EXPECT_EQ(dense.front(), bent.front());
  EXPECT_EQ(dense.back(), bent.back());
}

TEST(CatmullRom, CoincidentPointsAreDroppedAndBadInputRefused) {
  const std::vector<Vector3d> repeated{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0.5, 0}};
  const auto dense = resampleCatmullRom(repeated, false, 1e-3);
  for (std::size_t i = 1; i < dense.size(); ++i) EXPECT_GT((dense[i] - dense[i - 1]).norm(), 0.0);
  EXPECT_THROW(resampleCatmullRom({{0, 0, 0}, {NAN, 0, 0}}, false, 1e-3), InputError);
  EXPECT_THROW(resampleCatmullRom(repeated, false, 0.0), InputError);
}

TEST(SweptSolid, ACircleGivesTheTorusVolumeAndSurface) {
  const double R = 10.0, r = 1.0;
  const SolidMesh m = solidOf({swept(circle(R, 48), true, r)}, r / 5);
  const SolidCheck c = checkSolid(m);
  expectPrintable(c, 1);
  const double torus = 2 * M_PI * M_PI * R * r * r;
  EXPECT_NEAR(c.volume, torus, 0.01 * torus);
  // Every vertex, edge midpoint and face centre within r / 20 of the analytic tube.
  auto tubeError = [&](const Vector3d& x) { return std::abs(std::hypot(std::hypot(x.x(), x.y()) - R, x.z()) - r); };
  double worst = 0.0;
  for (const Vector3d& v : m.vertices) worst = std::max(worst, tubeError(v));
  for (const Eigen::Vector3i& t : m.triangles) {
    const Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &cc = m.vertices[t[2]];
    worst = std::max({worst, tubeError((a + b + cc) / 3), tubeError(0.5 * (a + b)), tubeError(0.5 * (b + cc)),
                      tubeError(0.5 * (cc + a))});
  }
  EXPECT_LT(worst, r / 20) << "worst deviation " << worst;
}

TEST(SweptSolid, TheErrorFallsWithTheVoxelSize) {
  const double R = 10.0, r = 1.0, torus = 2 * M_PI * M_PI * R * r * r;
  const double coarse = std::abs(checkSolid(solidOf({swept(circle(R, 48), true, r)}, r / 3)).volume - torus);
  const double fine = std::abs(checkSolid(solidOf({swept(circle(R, 48), true, r)}, r / 8)).volume - torus);
  EXPECT_LT(fine, coarse);
}

TEST(SweptSolid, AnOpenRodHasRoundCaps) {
  const double r = 0.5, L = 8.0;
  const SolidMesh m = solidOf({swept(line({0, 0, 0}, {L, 0, 0}, 9), false, r)}, r / 5);
  const SolidCheck c = checkSolid(m);
  expectPrintable(c, 1);
  const double capsule = M_PI * r * r * L + 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(c.volume, capsule, 0.01 * capsule);
  double reach = 0.0;  // the caps are half balls: the solid reaches r beyond each end
  for (const Vector3d& v : m.vertices) reach = std::max(reach, v.x() - L);
  EXPECT_NEAR(reach, r, r / 10);
}

TEST(SweptSolid, ACurveTighterThanItsTubeIsStillOneCleanSolid) {
  // A closed loop of radius r / 2 swept with r, and an open hairpin of radius 0.3 r.
  const double r = 1.0;
  std::vector<Vector3d> hairpin = line({-6, 0.3, 0}, {0, 0.3, 0}, 7);
  for (int i = 1; i < 12; ++i) {
    const double a = M_PI / 2 - M_PI * i / 12;
    hairpin.push_back(Vector3d(0.3 * std::cos(a), 0.3 * std::sin(a), 0));
  }
  for (const Vector3d& p : line({0, -0.3, 0}, {-6, -0.3, 0}, 7)) hairpin.push_back(p);
  const SolidCheck loop = checkSolid(solidOf({swept(circle(0.5 * r, 16), true, r)}, r / 5));
  expectPrintable(loop, 1);
  const SolidCheck pin = checkSolid(solidOf({swept(hairpin, false, r)}, r / 5));
  expectPrintable(pin, 1);
}

TEST(SweptSolid, ThreeCurvesCrossingAtOnePointAreOneSolid) {
  const double r = 0.5;
  std::vector<SpaceCurve> curves;
  for (int k = 0; k < 3; ++k) {
    const double a = M_PI * k / 3;
    const Vector3d d(std::cos(a), std::sin(a), 0.2 * (k - 1));
    curves.push_back(swept(line(-5 * d, 5 * d, 11), false, r));
  }
  expectPrintable(checkSolid(solidOf(curves, r / 5)), 1);
}

TEST(SweptSolid, TubesOverlappingAlongAStretchAreOneSolid) {
  // Side by side 0.4 r apart for 6 mm, then apart.
  const double r = 0.5;
  std::vector<Vector3d> a = line({-8, 2, 0}, {-3, 0.1, 0}, 6), b = line({-8, -2, 0}, {-3, -0.1, 0}, 6);
  for (const Vector3d& p : line({-2, 0.1, 0}, {3, 0.1, 0}, 6)) a.push_back(p);
  for (const Vector3d& p : line({-2, -0.1, 0}, {3, -0.1, 0}, 6)) b.push_back(p);
  a.push_back({8, 2, 0});
  b.push_back({8, -2, 0});
  expectPrintable(checkSolid(solidOf({swept(a, false, r), swept(b, false, r)}, r / 5)), 1);
}

TEST(SweptSolid, SeparateCurvesAreSeparateComponents) {
  const double r = 0.5;
  const SolidCheck c = checkSolid(solidOf({swept(circle(3, 24), true, r), swept(circle(3, 24, {10, 0, 0}), true, r)}, r / 5));
  expectPrintable(c, 2);
  ASSERT_EQ(c.componentVolume.size(), 2u);
  EXPECT_NEAR(c.componentVolume[0], c.componentVolume[1], 1e-3 * c.componentVolume[0]);
}

TEST(SweptSolid, CancellingReturnsNothing) {
  std::vector<Capsule> caps;
  appendCurveCapsules(swept(circle(10, 48), true, 1.0), 0, caps);
  VoxelMeshOptions o;
  o.voxelSize = 0.2;
  int calls = 0;
  EXPECT_FALSE(meshCapsuleUnion(caps, o, [&](double) { return ++calls < 3; }).has_value());
  EXPECT_EQ(calls, 3);
}

TEST(SweptSolid, TheResultDoesNotDependOnTheThreads) {
  std::vector<Capsule> caps;
  appendCurveCapsules(swept(circle(5, 32), true, 0.6), 0, caps);
  appendCurveCapsules(swept(line({-6, 0, -1}, {6, 0, 1}, 5), false, 0.4), 1, caps);
  VoxelMeshOptions o;
  o.voxelSize = 0.1;
  o.threads = 1;
  const SolidMesh one = *meshCapsuleUnion(caps, o);
  o.threads = 2;
  const SolidMesh two = *meshCapsuleUnion(caps, o);
  ASSERT_EQ(one.vertices.size(), two.vertices.size());
  ASSERT_EQ(one.triangles.size(), two.triangles.size());
  EXPECT_EQ(signedVolume(one), signedVolume(two));
}

TEST(SweptSolid, BadOptionsAreRefused) {
  std::vector<Capsule> caps{{Vector3d::Zero(), Vector3d::UnitX(), 0.5, 0}};
  VoxelMeshOptions o;
  EXPECT_THROW(meshCapsuleUnion(caps, o), InputError);  // voxel 0
  o.voxelSize = NAN;
  EXPECT_THROW(meshCapsuleUnion(caps, o), InputError);
  o.voxelSize = 0.1;
  EXPECT_THROW(meshCapsuleUnion({}, o), InputError);
  o.adaptivity = 2;
  EXPECT_THROW(meshCapsuleUnion(caps, o), InputError);
}

TEST(SolidCheckTest, FindsHolesFlipsAndSelfIntersections) {
  const SolidMesh good = solidOf({swept(circle(3, 24), true, 0.5)}, 0.1);
  SolidMesh open = good;
  open.triangles.pop_back();
  EXPECT_FALSE(checkSolid(open).closed);
  EXPECT_NE(checkSolid(open).problem(), "");
  SolidMesh flipped = good;
  for (Eigen::Vector3i& t : flipped.triangles) std::swap(t[1], t[2]);
  EXPECT_FALSE(checkSolid(flipped).outwardOriented);
  SolidMesh twice = good;  // a second copy, shifted into the first
  const int n = static_cast<int>(good.vertices.size());
  for (const Vector3d& v : good.vertices) twice.vertices.push_back(v + Vector3d(0.3, 0, 0));
  for (const Eigen::Vector3i& t : good.triangles) twice.triangles.push_back(t + Eigen::Vector3i::Constant(n));
  EXPECT_TRUE(checkSolid(twice).selfIntersecting);
  SolidMesh bowtie = good;  // a second ring touching the first at one vertex only
  const int m = static_cast<int>(good.vertices.size());
  const Eigen::Vector3d touch = good.vertices[static_cast<std::size_t>(good.triangles[0][0])];
  for (const Vector3d& v : good.vertices) bowtie.vertices.push_back(2 * touch - v);  // point reflection
  for (const Eigen::Vector3i& t : good.triangles) {
    Eigen::Vector3i u = t + Eigen::Vector3i::Constant(m);
    for (int k = 0; k < 3; ++k)
      if (t[k] == good.triangles[0][0]) u[k] = t[k];  // the shared vertex
    bowtie.triangles.push_back(u);
  }
  EXPECT_FALSE(checkSolid(bowtie).manifold);
  SolidMesh pinched = good;  // an edge on three faces
  pinched.triangles.push_back({good.triangles[0][0], good.triangles[0][1], good.triangles[5][2]});
  EXPECT_FALSE(checkSolid(pinched).manifold);
}

}  // namespace
}  // namespace cw::core
