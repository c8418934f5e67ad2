#include "commands/mesh_commands.h"

#include "commands/document.h"

namespace cw::commands {

ImportMeshCommand::ImportMeshCommand(Document& doc, core::ControlMesh before, std::string beforeSource,
                                     core::ControlMesh after, std::string afterSource)
    : QUndoCommand(QObject::tr("Import Mesh %1").arg(QString::fromStdString(afterSource))),
      doc_(doc), before_(std::move(before)), after_(std::move(after)),
      beforeSource_(std::move(beforeSource)), afterSource_(std::move(afterSource)) {}

void ImportMeshCommand::redo() { doc_.replaceMesh(after_, afterSource_); }
void ImportMeshCommand::undo() { doc_.replaceMesh(before_, beforeSource_); }

SetParametersCommand::SetParametersCommand(Document& doc, core::ProjectParameters before,
                                           core::ProjectParameters after)
    : QUndoCommand(QObject::tr("Change Parameters")), doc_(doc), before_(before), after_(after) {}

void SetParametersCommand::redo() { doc_.replaceParameters(after_); }
void SetParametersCommand::undo() { doc_.replaceParameters(before_); }

}  // namespace cw::commands
