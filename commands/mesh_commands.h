#pragma once
#include "core/mesh/control_mesh.h"
#include "core/project/project.h"

#include <QUndoCommand>
#include <string>

namespace cw::commands {

class Document;

/** Replaces the control mesh; keeps both meshes so undo never re-reads a file. */
class ImportMeshCommand : public QUndoCommand {
public:
  ImportMeshCommand(Document& doc, core::ControlMesh before, std::string beforeSource,
                    core::ControlMesh after, std::string afterSource);
  void redo() override;
  void undo() override;

private:
  Document& doc_;
  core::ControlMesh before_, after_;
  std::string beforeSource_, afterSource_;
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
