#include "core/analysis/material_presets.h"

namespace cw::core {

const std::vector<MaterialPreset>& materialPresets() {
  // Printed-part values from common datasheets, rounded: what a designer would type anyway.
  static const std::vector<MaterialPreset> presets = {
      {"PA12 (laser sintered)", 1700.0, 0.40, 1.01},
      {"PA11 (laser sintered)", 1600.0, 0.40, 1.05},
      {"PLA (filament)", 3500.0, 0.36, 1.24},
      {"Standard resin (SLA)", 2500.0, 0.40, 1.18},
      {"TPU 95A (flexible)", 26.0, 0.48, 1.20},
      {"Sterling silver (cast)", 76000.0, 0.37, 10.36},
      {"Stainless steel 316L (metal printed)", 193000.0, 0.30, 7.99},
  };
  return presets;
}

const MaterialPreset* findMaterialPreset(const std::string& name) {
  for (const MaterialPreset& p : materialPresets())
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace cw::core
