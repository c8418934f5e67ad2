#pragma once
#include "core/mesh/mesh_import.h"
#include "core/project/project.h"

#include <filesystem>

namespace cw::app::cli {

/** A mesh file or a project's embedded mesh, with the project's parameters (or defaults). */
struct LoadedSurface {
  core::ControlMesh mesh;
  core::ProjectParameters parameters;
};

inline LoadedSurface loadSurface(const std::string& path) {
  if (std::filesystem::path(path).extension() == ".cwk") {
    core::Project p = core::loadProject(path);
    return {std::move(p.mesh), p.parameters};
  }
  return {core::importMesh(path).mesh, {}};
}

}  // namespace cw::app::cli
