// The printability report: near misses and loose parts found where they were planted and
// nowhere else, and bad requests refused before anything is built.
#include "core/fabrication/fabrication.h"
#include "core/fabrication/near_misses.h"
#include "core/mesh/sample_meshes.h"
#include "core/solver/analytic_surfaces.h"
#include "core/solver/curve_placement.h"
#include "core/util/input_error.h"
#include "tests/core/solver_test_support.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cw::core {
namespace {

using Eigen::Vector3d;

SpaceCurve ring(const Vector3d& centre, double radius, double rod) {
  SpaceCurve c{{}, true, rod};
  for (int i = 0; i < 200; ++i)
    c.points.push_back(centre + radius * Vector3d(std::cos(i * M_PI / 100), std::sin(i * M_PI / 100), 0));
  return c;
}

TEST(NearMisses, APlantedGapIsFoundWithItsPlaceAndSize) {
  const double r = 0.4, gap = 0.3;  // below the 0.5 mm gap that matters
  const std::vector<SpaceCurve> curves{ring({0, 0, 0}, 3, r), ring({6 + 2 * r + gap, 0, 0}, 3, r), ring({0, 20, 0}, 3, r)};
  const auto misses = findNearMisses(curves, {}, 0.5);
  ASSERT_EQ(misses.size(), 1u);
  const NearMiss& m = misses[0];
  EXPECT_EQ(m.curveA, 0);
  EXPECT_EQ(m.curveB, 1);
  EXPECT_NEAR(m.gap, gap, 1e-3);
  EXPECT_FALSE(m.fused());
  EXPECT_LT((m.location() - Vector3d(3 + r + gap / 2, 0, 0)).norm(), 0.01);
  const double length = 2 * M_PI * 3;  // ring 0 starts at its point nearest ring 1 (t = 0 = length)
  EXPECT_LT(std::min(std::abs(m.tA), std::abs(length - m.tA)), 0.05);
  EXPECT_NEAR(m.tB, M_PI * 3, 0.05);
}

TEST(NearMisses, OverlappingTubesAreFusedAndAJointIsNotAMiss) {
  const double r = 0.4;
  const std::vector<SpaceCurve> touching{ring({0, 0, 0}, 3, r), ring({6 + r, 0, 0}, 3, r)};  // centre lines r apart
  const auto fused = findNearMisses(touching, {}, 0.5);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_TRUE(fused[0].fused());
  // The same two rings connected where they touch: the joint is meant, nothing to report.
  const CurveJoint joint{1, 0, Vector3d(3 + r, 0, 0), Vector3d(3, 0, 0)};
  EXPECT_TRUE(findNearMisses(touching, {joint}, 0.5).empty());
}

TEST(NearMisses, ACleanNetworkHasNone) {
  std::vector<SpaceCurve> curves;
  for (int i = 0; i < 4; ++i) curves.push_back(ring({8.0 * i, 0, 0}, 3, 0.4));
  EXPECT_TRUE(findNearMisses(curves, {}, 0.5).empty());
  EXPECT_TRUE(findNearMisses({ring({0, 0, 0}, 0.3, 0.4)}, {}, 0.5).empty());  // a tight loop is no miss
}

TEST(NearMisses, ACurveComingBackToItselfCounts) {
  // A U whose arms run 1.0 mm apart (centre lines) with rods of 0.4 mm: a 0.2 mm gap.
  SpaceCurve u{{}, false, 0.4};
  for (int i = 0; i <= 20; ++i) u.points.push_back({i * 0.5, 0.5, 0});
  for (int i = 1; i < 20; ++i) {
    const double a = M_PI / 2 - M_PI * i / 20;
    u.points.push_back({10 + 0.5 * std::cos(a), 0.5 * std::sin(a), 0});
  }
  for (int i = 0; i <= 20; ++i) u.points.push_back({10 - i * 0.5, -0.5, 0});
  const auto misses = findNearMisses({u}, {}, 0.5);
  ASSERT_EQ(misses.size(), 1u);
  EXPECT_EQ(misses[0].curveA, 0);
  EXPECT_EQ(misses[0].curveB, 0);
  EXPECT_NEAR(misses[0].gap, 0.2, 1e-6);
}

/** Circles on a flat disk (unit hexagon, model size 100 mm: about 37.8 mm per unit). */
class FlatNetwork : public ::testing::Test {
protected:
  FlatNetwork() : plane_(makeDiskPatch(8, 0.0)), net_(plane_.faceCount()) {}
  int addCircle(double x, double y, double radius) {
    return net_.addCurve(makeEmbeddedCurve(plane_, test::planarPoint(plane_.mesh(), x, y), Vector3d(1, 0, 0),
                                           regularPolygon(40), true, radius));
  }
  FabricationOptions options() const {
    FabricationOptions o;
    o.rodRadiusMm = 0.5;
    return o;
  }
  double mmPerUnit() const { return params_.modelSizeMm / plane_.scale(); }
  PlanarMeshSurface plane_;
  Network net_;
  ProjectParameters params_;
};

TEST_F(FlatNetwork, ALoosePartIsNamedAndTheMainPartComesFirst) {
  addCircle(-0.3, 0, 0.2);
  addCircle(0.1, 0, 0.2);  // touches the first: their tubes fuse
  addCircle(0.5, 0.5, 0.08);  // alone
  const auto result = fabricateSolid(net_, plane_, params_, options());
  ASSERT_TRUE(result.has_value());
  const PrintabilityReport& r = result->report;
  ASSERT_EQ(r.parts.size(), 2u);
  EXPECT_EQ(r.parts[0].curves, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.parts[1].curves, (std::vector<int>{2}));
  EXPECT_GT(r.parts[0].volume, r.parts[1].volume);
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("loose part (curve 2,") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(r.nearMisses.size(), 1u);  // the two touching circles, not connected
}

TEST_F(FlatNetwork, LoosePartsCanBeLeftOut) {
  addCircle(-0.3, 0, 0.2);
  addCircle(0.5, 0.5, 0.08);
  const auto all = fabricateSolid(net_, plane_, params_, options());
  FabricationOptions o = options();
  o.mainPartOnly = true;
  const auto main = fabricateSolid(net_, plane_, params_, o);
  ASSERT_TRUE(all && main);
  EXPECT_EQ(main->check.components, 1);
  EXPECT_EQ(main->check.problem(), "");
  EXPECT_NEAR(signedVolume(main->solid), all->report.parts[0].volume, 1e-9 * all->report.parts[0].volume);
  EXPECT_NEAR(main->report.volume, all->report.parts[0].volume, 1e-9 * main->report.volume);
  EXPECT_LT(main->report.triangles, all->report.triangles);
  EXPECT_EQ(main->report.triangles, main->solid.triangleCount());
  EXPECT_EQ(main->report.parts.size(), 2u);  // still listed
  ASSERT_FALSE(main->report.warnings.empty());
  EXPECT_NE(main->report.warnings[0].find("left out of the export"), std::string::npos);
  for (const Eigen::Vector3d& v : main->solid.vertices) EXPECT_LT(v.x(), 0.1 * mmPerUnit());  // only the left circle
}

TEST_F(FlatNetwork, AConnectedNetworkIsOnePartWithNothingToReport) {
  addCircle(-0.3, 0, 0.2);
  addCircle(0.1, 0, 0.2);
  net_.addConnection({0, net_.curve(0).rest.length * 0.0, 1, net_.curve(1).rest.length * 0.5});
  const auto result = fabricateSolid(net_, plane_, params_, options());
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->report.parts.size(), 1u);
  EXPECT_TRUE(result->report.nearMisses.empty());
  EXPECT_TRUE(result->report.warnings.empty()) << result->report.warnings.front();
  EXPECT_EQ(result->check.problem(), "");
  // The solid is in millimetres: about the two circles' extent at the printed size.
  const Vector3d size = result->report.boxMax - result->report.boxMin;
  EXPECT_NEAR(size.x(), (0.2 + 0.4 + 0.2) * mmPerUnit() + 1.0, 0.2);
  EXPECT_NEAR(size.z(), 1.0, 0.05);  // one rod diameter: the disk is flat
}

TEST_F(FlatNetwork, ThinRodsAreWarnedAbout) {
  addCircle(0, 0, 0.2);
  FabricationOptions o = options();
  o.rodRadiusMm = 0.3;  // 0.6 mm against the 0.8 mm default
  const auto result = fabricateSolid(net_, plane_, params_, o);
  ASSERT_TRUE(result.has_value());
  ASSERT_EQ(result->report.warnings.size(), 1u);
  EXPECT_NE(result->report.warnings[0].find("minimum feature"), std::string::npos);
}

TEST_F(FlatNetwork, PerCurveRadiiAreUsed) {
  addCircle(-0.3, 0, 0.15);
  addCircle(0.3, 0, 0.15);
  FabricationOptions o = options();
  o.curveRadiusMm[1] = 1.0;
  const auto result = fabricateSolid(net_, plane_, params_, o);
  ASSERT_TRUE(result.has_value());
  ASSERT_EQ(result->report.parts.size(), 2u);
  // Same length, twice the radius: four times the volume.
  EXPECT_EQ(result->report.parts[0].curves, std::vector<int>{1});
  EXPECT_NEAR(result->report.parts[0].volume / result->report.parts[1].volume, 4.0, 0.1);
}

TEST_F(FlatNetwork, BadRequestsAreRefusedWithTheReason) {
  auto refuses = [&](const FabricationOptions& o, const std::string& words) {
    try {
      fabricateSolid(net_, plane_, params_, o);
      ADD_FAILURE() << "accepted; expected: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refuses(options(), "no curves");
  addCircle(0, 0, 0.2);
  FabricationOptions o = options();
  for (double bad : {-1.0, double(NAN), double(INFINITY)}) {
    o.rodRadiusMm = bad;
    refuses(o, "rod radius must be positive");
  }
  o.rodRadiusMm = 20;  // a fifth of the 100 mm model
  refuses(o, "swallows the model");
  o = options();
  o.voxelMm = 0.4;
  refuses(o, "too coarse");
  o.voxelMm = -0.1;
  refuses(o, "voxel size must be positive");
  o = options();
  o.voxelMm = 0.001;
  refuses(o, "GB of memory");
  o = options();
  o.memoryBudgetBytes = 1000;  // nothing fits: said so, and no endless search
  refuses(o, "even the coarsest voxel");
  o = options();
  o.curveRadiusMm[3] = 0.5;
  refuses(o, "curve 3");
  o = options();
  o.modelSizeMm = NAN;
  refuses(o, "model size");
}

TEST_F(FlatNetwork, CancellingReturnsNothing) {
  addCircle(0, 0, 0.2);
  EXPECT_FALSE(fabricateSolid(net_, plane_, params_, options(), [](double f) { return f < 0.3; }).has_value());
}

}  // namespace
}  // namespace cw::core
