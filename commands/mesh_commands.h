#pragma once
#include <memory>
#include "core/mesh/control_mesh.h"
#include "core/project/project.h"

#include <QUndoCommand>
#include <string>
#include <vector>

namespace cw::core { class LimitSurface; }

namespace cw::commands {

class Document;

/** What replacing the surface replaces: the mesh, where it came from, and the network on it
 *  (curves live in the old mesh's triangles, so a new mesh starts with an empty network). */
struct SurfaceState {
  core::ControlMesh mesh;
  std::string source;
  core::Network network{0};
  core::ProjectParameters parameters;  ///< the rod radius follows the surface's size
  /** The mesh's limit surface if it was built (null: built on first use), so undo and redo
   *  swap surfaces instead of building them again. */
  std::shared_ptr<const core::LimitSurface> surface;
  std::vector<double> sizing;  ///< per control vertex of this mesh (empty: none)
};

/** A change of the sizing field (a brush stroke, a fill): the whole field before and after. */
class SizingEditCommand : public QUndoCommand {
public:
  SizingEditCommand(Document& doc, std::vector<double> before, std::vector<double> after, const QString& text);
  void redo() override;
  void undo() override;

private:
  Document& doc_;
  std::vector<double> before_, after_;
};

/** Replaces the control mesh; keeps both states so undo never re-reads a file. */
class ImportMeshCommand : public QUndoCommand {
public:
  /** `repaired`: what a repair on import changed, for the undo entry's name (empty: none). */
  /** `text` names the undo step when given (else "Import Mesh <source>"). */
  ImportMeshCommand(Document& doc, SurfaceState before, SurfaceState after, const QString& repaired = {},
                    const QString& text = {});
  void redo() override;
  void undo() override;

private:
  Document& doc_;
  SurfaceState before_, after_;
};

/** Changes project parameters (rod radius, model size, display level). */
class SetParametersCommand : public QUndoCommand {
public:
  SetParametersCommand(Document& doc, core::ProjectParameters before, core::ProjectParameters after);
  void redo() override;
  void undo() override;

private:
  Document& doc_;
  core::ProjectParameters before_, after_;
};

}  // namespace cw::commands
