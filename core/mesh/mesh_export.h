#pragma once
#include "core/mesh/control_mesh.h"

#include <string>

namespace cw::core {

/** OBJ text of a triangle mesh, positions with round-trip precision. */
std::string meshToObj(const ControlMesh& mesh, const std::string& comment = {});

/** Atomic write of meshToObj. */
void writeObj(const ControlMesh& mesh, const std::string& path, const std::string& comment = {});

}  // namespace cw::core
