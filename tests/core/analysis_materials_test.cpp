#include "core/analysis/material_presets.h"
#include "core/analysis/modal_analysis.h"
#include "core/analysis/rod_input.h"
#include "tests/core/analysis_networks.h"

#include <gtest/gtest.h>
#include <set>

using namespace cw::core;
using namespace cw::test;

namespace {

RodMaterial rodMaterial(const MaterialPreset& p) {
  RodMaterial m;
  m.youngsModulus = p.youngsModulusMpa;
  m.poissonRatio = p.poissonRatio;
  m.density = p.densityGPerCm3 * 1e-9;  // g/cm^3 -> t/mm^3
  return m;
}

}  // namespace

TEST(MaterialPresets, PA12ComesFirstAndIsTheRodDefault) {
  const MaterialPreset& first = materialPresets().front();
  const RodMaterial defaults;
  EXPECT_EQ(first.name, "PA12 (laser sintered)");
  EXPECT_DOUBLE_EQ(rodMaterial(first).youngsModulus, defaults.youngsModulus);
  EXPECT_DOUBLE_EQ(rodMaterial(first).poissonRatio, defaults.poissonRatio);
  EXPECT_DOUBLE_EQ(rodMaterial(first).density, defaults.density);
}

TEST(MaterialPresets, EveryPresetIsAValidMaterialWithAUniqueName) {
  std::set<std::string> names;
  for (const MaterialPreset& p : materialPresets()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_GT(p.youngsModulusMpa, 0) << p.name;
    EXPECT_GT(p.densityGPerCm3, 0) << p.name;
    EXPECT_GT(p.poissonRatio, -1.0) << p.name;
    EXPECT_LT(p.poissonRatio, 0.5) << p.name;
    EXPECT_EQ(findMaterialPreset(p.name), &p);
  }
  EXPECT_EQ(findMaterialPreset("unobtainium"), nullptr);
}

// Beam theory: a free-free rod's bending eigenvalue omega^2 is proportional to E / rho (I and A
// are the section's), so the material alone rescales the first bending pair by that ratio.
TEST(MaterialPresets, BendingEigenvaluesScaleWithStiffnessOverDensity) {
  const MaterialPreset* pa12 = findMaterialPreset("PA12 (laser sintered)");
  const MaterialPreset* silver = findMaterialPreset("Sterling silver (cast)");
  ASSERT_TRUE(pa12 && silver);
  auto firstBending = [](const MaterialPreset& p) {
    RodNetworkInput in;
    in.rodRadius = 0.5;
    in.material = rodMaterial(p);
    in.curves.push_back(straightLine({0, 0, 0}, {100, 0, 0}, 41));
    RodModelOptions opt;
    opt.segmentLength = 2.5;
    const auto r = computeModes(RodModel::build(in, opt));
    EXPECT_TRUE(r);
    return r ? r->eigenvalues[0] : 0.0;
  };
  const double ratio = firstBending(*silver) / firstBending(*pa12);
  const double expected = (silver->youngsModulusMpa / silver->densityGPerCm3) / (pa12->youngsModulusMpa / pa12->densityGPerCm3);
  EXPECT_NEAR(ratio, expected, 1e-6 * expected);
}
