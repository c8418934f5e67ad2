#pragma once
#include "core/mesh/control_mesh.h"
#include "core/mesh/mesh_repair.h"
#include "core/mesh/mesh_validation.h"

#include <string>

namespace cw::core {

struct MeshImportResult {
  ControlMesh mesh;
  MeshBuildNotes notes;
  std::string format;  ///< "obj", "off", "ply" or "stl"
  MeshRepairReport repair;  ///< what a repair changed (all zero without one)
};

struct MeshImportOptions {
  /** Repair what can be repaired (repairSoup) before validating; without it, strict. */
  bool repair = false;
  MeshRepairOptions repairOptions;
};

/** Reads OBJ, OFF, PLY or STL (ASCII and binary) through OpenMesh, welds STL triangle soups,
 *  triangulates polygons and validates. Throws InputError with a one-line reason that names
 *  the file and, where it can, the line, vertex or face. */
MeshImportResult importMesh(const std::string& path, const MeshImportOptions& options = {});

/** The same from a file's bytes already in memory: `ext` names the format ("obj", "off",
 *  "ply", "stl") and `name` the file in messages. */
MeshImportResult importMeshBytes(const std::string& bytes, const std::string& ext, const std::string& name,
                                 const MeshImportOptions& options = {});

/** The mesh formats importMesh accepts, as lower-case extensions. */
const std::vector<std::string>& supportedMeshFormats();

}  // namespace cw::core
