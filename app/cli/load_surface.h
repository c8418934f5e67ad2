#pragma once
#include "core/mesh/mesh_import.h"
#include "core/project/project.h"

#include <filesystem>

namespace cw::app::cli {

/** A mesh file or a project's embedded mesh, with the project's parameters (or defaults). */
struct LoadedSurface {
  core::ControlMesh mesh;
  core::ProjectParameters parameters;
  core::Network network{0};  ///< empty for a mesh file
  core::ProjectSettings settings;  ///< what the project remembers (analysis settings, camera)
};

/** `repair`: a mesh file is repaired on import (see core::repairSoup). */
inline LoadedSurface loadSurface(const std::string& path, bool repair = false) {
  if (std::filesystem::path(path).extension() == ".cwk") {
    core::Project p = core::loadProject(path);
    return {std::move(p.mesh), p.parameters, std::move(p.network), p.settings};
  }
  core::MeshImportOptions options;
  options.repair = repair;
  core::ControlMesh mesh = core::importMesh(path, options).mesh;
  const int faces = mesh.faceCount();
  return {std::move(mesh), {}, core::Network(faces), {}};
}

}  // namespace cw::app::cli
