#pragma once
// Turning a packing's contacts into connections, so the packing prints as one piece.
#include "core/solver/embedding_surface.h"
#include "core/solver/network.h"

#include <vector>

namespace cw::core {

/** One connection per pair of different curves that come within `reach` of each other and are
 *  not connected yet: at their closest points, as rest arc lengths (edges interpolated). Pairs
 *  in curve order; deterministic. */
std::vector<Connection> contactConnections(const EmbeddingSurface& surface, const Network& network, double reach);

}  // namespace cw::core
