#pragma once
#include "core/mesh/control_mesh.h"
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_validation.h"
#include "core/sketch/sketch.h"

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace cw::core {

/** The `curvework-cli info` report of a mesh: counts, boundary loops, components, Euler
 *  characteristic, genus (closed only), valence histogram, bounding box, findings. */
nlohmann::json meshInfoJson(const ControlMesh& mesh, const MeshBuildNotes& notes);

/** A sketch's curves (closed, control points, length, connection count) and its connection
 *  points (curves, parameters, position). */
nlohmann::json sketchInfoJson(const Sketch& sketch);

/** Info of a mesh or project file, chosen by extension (.cwk is a project). Throws InputError. */
nlohmann::json fileInfoJson(const std::string& path, const MeshImportOptions& options = {});

}  // namespace cw::core
