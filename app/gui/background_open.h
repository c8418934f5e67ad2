#pragma once
#include "core/mesh/mesh_import.h"
#include "core/project/project.h"

#include <QString>
#include <memory>
#include <optional>

class QWidget;
namespace cw::core { class LimitSurface; }

namespace cw::app {

/** A project read from its file, with its limit surface built (null without a mesh). */
struct OpenedProject {
  core::Project project;
  std::shared_ptr<const core::LimitSurface> surface;
};

/** A mesh file read, with its limit surface built. */
struct ImportedMesh {
  core::MeshImportResult result;
  std::shared_ptr<const core::LimitSurface> surface;
};

/** Read a project or a mesh and build its limit surface (about 2 s for the bunny), its search
 *  tree and the tessellations the view draws at `displayLevel` (a project: its own) on a
 *  worker, while the event loop goes on: the window keeps drawing, and a busy dialog with Cancel
 *  appears if it takes long. std::nullopt with `error` saying why when the file is refused, and
 *  with `error` empty when the designer cancels (the worker's result is then dropped). */
std::optional<OpenedProject> openInBackground(QWidget* parent, const QString& path, QString* error);
std::optional<ImportedMesh> importInBackground(QWidget* parent, const QString& path,
                                               const core::MeshImportOptions& options, int displayLevel,
                                               QString* error);

}  // namespace cw::app
