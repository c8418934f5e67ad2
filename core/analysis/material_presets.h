#pragma once
#include <string>
#include <vector>

namespace cw::core {

/** A printable material as the analysis needs it. Typical datasheet values for the printed
 *  part (not the raw polymer or alloy): E in MPa, density in g/cm^3. */
struct MaterialPreset {
  std::string name;
  double youngsModulusMpa = 0;
  double poissonRatio = 0;
  double densityGPerCm3 = 0;
};

/** The materials the workstation offers, PA12 (laser sintered, RodMaterial's default) first. */
const std::vector<MaterialPreset>& materialPresets();

/** The preset of that name, or null. */
const MaterialPreset* findMaterialPreset(const std::string& name);

}  // namespace cw::core
