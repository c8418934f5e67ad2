#pragma once
#include "core/mesh/control_mesh.h"

namespace cw::core {

/** Uniform Loop subdivision, `levels` times, through OpenMesh's LoopT subdivider. Used as an
 *  independent reference for the limit surface and for quick display refinement. */
ControlMesh loopRefine(const ControlMesh& mesh, int levels);

}  // namespace cw::core
