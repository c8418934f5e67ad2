#pragma once
#include "core/fabrication/fabrication.h"

#include <nlohmann/json.hpp>

namespace cw::core {

/** The report as JSON (the keys are listed in docs/fabrication.md). */
nlohmann::json printabilityJson(const PrintabilityReport& report, const SolidCheck& check);

}  // namespace cw::core
