// Deformable packing on any control mesh (section 4.3): farthest-point placement, small start
// clear of every other curve, growth by the network solver without crossings.
#include "core/mesh/mesh_import.h"
#include "core/mesh/sample_meshes.h"
#include "core/solver/network_queries.h"
#include "core/solver/pack_sphere.h"
#include "core/solver/pack_surface.h"
#include "core/surface/geodesic_distance.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "tests/core/pack_test_support.h"
#include "tests/test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace cw::core;
using namespace cw::test;
using Eigen::Vector3d;

TEST(PackSurface, OnTheIcosphereItGrowsLikePackSphere) {
  PackSphereOptions so;
  so.curves = 13;
  so.iterations = 30;
  const PackSphereResult sphere = packSphere(so);

  const ControlMesh mesh = makeIcosphere(so.meshLevel);
  const LimitSurface surface(mesh);
  PackSurfaceOptions o;
  o.curves = so.curves;
  o.iterations = so.iterations;
  o.seeding = PackSeeding::FarthestPoint;  // spread evenly, as pack-sphere's are
  const PackSurfaceSetup start = makePackSurface(mesh, o);
  const PackSurfaceResult r = packSurface(mesh, o);

  // The same physical set-up: the sphere's bounding-box diagonal is close to the reference.
  EXPECT_NEAR(r.network.parameters().rodRadius, 0.01, 1e-3);
  EXPECT_NEAR(r.network.parameters().stiffness.scale, 100.0, 1.0);
  EXPECT_NEAR(r.targetScale, sphere.targetScale, 1e-9);
  EXPECT_EQ(start.shrunkCurves, 0);
  EXPECT_EQ(r.shrunkCurves, 0);

  ASSERT_EQ(r.network.curveCount(), 13);
  EXPECT_EQ(r.dofs, sphere.dofs);
  EXPECT_EQ(r.energy.size(), 30u);
  EXPECT_LT(r.energy.back(), r.energy.front());
  double grown = 0, grownSphere = 0;
  for (int c = 0; c < 13; ++c) {
    EXPECT_GT(r.network.curve(c).scale, start.network.curve(c).scale) << "curve " << c;
    grown += r.network.curve(c).scale;
    grownSphere += sphere.network.curve(c).scale;
  }
  // Started from a different placement, so not the same numbers, but the same growth.
  EXPECT_NEAR(grown / grownSphere, 1.0, 0.15);
  // They came into contact (within d_max), and stayed apart.
  EXPECT_LT(r.minCurveDistance, r.network.parameters().dMax);
  EXPECT_GE(r.minCurveDistance, r.dMin);
  const auto x = positions(surface, r.network);
  EXPECT_TRUE(allFinite(x));
  EXPECT_EQ(pairsCloserThan(x, r.dMin), 0);
}

TEST(PackSurface, OnTheBunnyCirclesGrowAndNeverComeWithinDMin) {
  PackSurfaceOptions o;
  o.curves = 20;
  o.iterations = 40;
  const PackSurfaceSetup start = makePackSurface(bunnyMesh(), o);
  ASSERT_EQ(start.network.curveCount(), 20);
  // Lengths follow the bunny's size, not the sphere's.
  EXPECT_NEAR(start.network.parameters().rodRadius, o.rodRadius * bunny().scale(), 1e-12);
  EXPECT_GT(start.network.parameters().rodRadius, 0.04);
  const double dMin = start.network.parameters().dMin();
  EXPECT_EQ(pairsCloserThan(positions(bunny(), start.network), start.network.parameters().dMax), 0);

  int steps = 0;
  const PackSurfaceResult r = packSurface(bunnyMesh(), o, [&](const PackStep&) { return ++steps, true; });
  EXPECT_EQ(steps, 40);
  EXPECT_FALSE(r.cancelled);
  ASSERT_EQ(r.network.curveCount(), 20);
  // Growth on the bunny is slow (the solver's regulariser is large there), but steady.
  double growth = 0;
  for (int c = 0; c < 20; ++c) {
    EXPECT_TRUE(std::isfinite(r.network.curve(c).scale));
    EXPECT_GT(r.network.curve(c).scale, start.network.curve(c).scale) << "curve " << c;
    EXPECT_LE(r.network.curve(c).scale, r.targetScale) << "curve " << c;
    growth += r.network.curve(c).scale / start.network.curve(c).scale / 20;
  }
  EXPECT_GT(growth, 1.1);
  for (double e : r.energy) EXPECT_TRUE(std::isfinite(e));
  EXPECT_GE(r.minCurveDistance, dMin);
  const auto x = positions(bunny(), r.network);
  EXPECT_TRUE(allFinite(x));
  EXPECT_EQ(pairsCloserThan(x, dMin), 0);
}

TEST(PackSurface, FarthestPointSamplesAreSpreadOut) {
  const GeodesicDistance geodesics(bunny(), 1);
  const int n = 20;
  const std::vector<SurfacePoint> samples = farthestPointSamples(geodesics, n);
  ASSERT_EQ(samples.size(), std::size_t(n));
  std::vector<Vector3d> x;
  for (const SurfacePoint& p : samples) x.push_back(bunny().position(p));
  const double spread = minPairDistance(x);

  // Points placed at random by area, the median of a few draws.
  const LimitTessellation& t = geodesics.tessellation();
  std::vector<double> area(t.triangles.rows());
  for (Eigen::Index f = 0; f < t.triangles.rows(); ++f) {
    const Vector3d a = t.positions.row(t.triangles(f, 0)), b = t.positions.row(t.triangles(f, 1)),
                   c = t.positions.row(t.triangles(f, 2));
    area[f] = (b - a).cross(c - a).norm();
  }
  std::mt19937 rng(7);
  std::discrete_distribution<int> pick(area.begin(), area.end());
  std::vector<double> random;
  for (int draw = 0; draw < 9; ++draw) {
    std::vector<Vector3d> y;
    for (int i = 0; i < n; ++i) y.push_back(bunny().position(t.pointIn(pick(rng), Vector3d::Constant(1.0 / 3))));
    random.push_back(minPairDistance(y));
  }
  std::nth_element(random.begin(), random.begin() + 4, random.end());
  EXPECT_GT(spread, 3 * random[4]);
  // Same input, same points.
  EXPECT_EQ(farthestPointSamples(geodesics, n), samples);
}

TEST(PackSurface, DoesNotDependOnTheModelUnits) {
  ControlMesh big = bunnyMesh();
  big.vertices *= 1000.0;
  PackSurfaceOptions o;
  o.curves = 6;
  o.iterations = 5;
  const PackSurfaceResult a = packSurface(bunnyMesh(), o), b = packSurface(big, o);
  ASSERT_EQ(a.network.curveCount(), b.network.curveCount());
  EXPECT_NEAR(b.targetScale, 1000 * a.targetScale, 1e-9 * b.targetScale);
  EXPECT_NEAR(b.network.parameters().rodRadius, 1000 * a.network.parameters().rodRadius, 1e-12 * b.targetScale);
  for (int c = 0; c < a.network.curveCount(); ++c) {
    EXPECT_NEAR(b.network.curve(c).scale, 1000 * a.network.curve(c).scale, 1e-6 * b.network.curve(c).scale);
    for (std::size_t i = 0; i < a.network.curve(c).points.size(); ++i) {
      EXPECT_EQ(a.network.curve(c).points[i].face, b.network.curve(c).points[i].face);
      EXPECT_NEAR(a.network.curve(c).points[i].u, b.network.curve(c).points[i].u, 1e-6);
    }
  }
  ASSERT_EQ(a.energy.size(), b.energy.size());
  EXPECT_NEAR(a.energy.back(), b.energy.back(), 1e-6 * a.energy.back());
}

TEST(PackSurface, StaysClearOfTheBoundary) {
  const ControlMesh mesh = makeDiskPatch(6, 0.2);
  const LimitSurface disk(mesh);
  PackSurfaceOptions o;
  o.curves = 4;
  o.iterations = 10;
  const PackSurfaceResult r = packSurface(mesh, o);
  ASSERT_EQ(r.network.curveCount(), 4);
  for (double e : r.energy) EXPECT_TRUE(std::isfinite(e));
  const auto x = positions(disk, r.network);
  EXPECT_TRUE(allFinite(x));
  EXPECT_EQ(pairsCloserThan(x, r.dMin), 0);
}

TEST(PackSurface, CancelsFromTheProgressCallback) {
  PackSurfaceOptions o;
  o.curves = 5;
  o.iterations = 50;
  const PackSurfaceResult r = packSurface(makeIcosphere(2), o, [](const PackStep& s) { return s.iteration < 2; });
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.energy.size(), 3u);
}

TEST(PackSurface, RefusesBadOptions) {
  const ControlMesh mesh = makeIcosphere(2);
  auto refused = [&](auto change) {
    PackSurfaceOptions o;
    o.curves = 5;
    o.iterations = 1;
    change(o);
    try {
      makePackSurface(mesh, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused([](auto& o) { o.curves = 0; }).find("at least one curve"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.coverage = 0; }).find("coverage"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.coverage = NAN; }).find("coverage"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.iterations = -1; }).find("iterations"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.vertices = 2; }).find("vertices"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.rodRadius = 0; }).find("rod radius"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.dMax = 0.4 * o.rodRadius; }).find("d_max"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.startFraction = 1; }).find("start fraction"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.curves = 20000; }).find("too many curves"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.rodRadius = 0.2; o.dMax = 0.4; }).find("too many curves"), std::string::npos);
  EXPECT_EQ(refused([](auto&) {}), "");
  const LimitSurface surface(mesh);
  EXPECT_THROW(farthestPointSamples(GeodesicDistance(surface, 0), 0), InputError);
}

