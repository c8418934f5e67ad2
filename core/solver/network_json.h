#pragma once
#include "core/solver/network.h"

#include <nlohmann/json.hpp>

namespace cw::core {

/** The network as JSON, for the "network" object of a project file (docs/file-format.md):
 *  face count, parameters with all stiffnesses, curves (rest edge lengths and curvatures,
 *  surface points as [face, u, v], scale, target scale or null, locked), connections, pins
 *  and pulls. Doubles round-trip exactly. */
nlohmann::json networkToJson(const Network& network);

/** Parses and validates through the Network mutators; throws InputError naming the element
 *  ("network.curves[2].points[5]: ...") for missing or ill-typed fields and for anything the
 *  network itself refuses. If `faceCount` is given, the stored face count must equal it (the
 *  network must belong to the project's surface). */
Network networkFromJson(const nlohmann::json& j, std::optional<int> faceCount = std::nullopt);

}  // namespace cw::core
