#pragma once
// What the two halves of the packing (seeding in pack_seeding.cpp, growth in pack_surface.cpp)
// share; not for use elsewhere.
#include "core/solver/pack_surface.h"

#include <memory>
#include <string>

namespace cw::core::pack {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v);

/** The mesh's limit surface scaled to the reference size, and the factor back. */
struct Reference {
  double lambda = 1.0;  ///< model units per reference unit
  std::unique_ptr<LimitSurface> surface;
};
Reference atReferenceSize(const ControlMesh& mesh);

/** The options in reference units: sizes divided by lambda, keep-outs scaled down. */
PackSurfaceOptions atReference(const PackSurfaceOptions& o, double lambda);

/** The options' shapes, or circles of o.vertices vertices when it names none. */
std::vector<PackShape> shapesOf(const PackSurfaceOptions& o);

void checkOptions(const PackSurfaceOptions& o, int controlVertices);

/** A network scaled by lambda (curves' scales and targets), with its connections, pins and
 *  locks, and `params`; pulls are dropped. */
Network rescaled(const Network& net, double lambda, const NetworkParameters& params);

/** The packing's start on the reference-size surface, in its units; nullopt when `progress`
 *  asked to stop. */
std::optional<PackSurfaceSetup> start(const LimitSurface& surface, const PackSurfaceOptions& o,
                                      const PackProgressFraction& progress = {});

}  // namespace cw::core::pack
