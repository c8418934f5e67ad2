#include "commands/mesh_commands.h"

#include "commands/document.h"

namespace cw::commands {

ImportMeshCommand::ImportMeshCommand(Document& doc, SurfaceState before, SurfaceState after, const QString& repaired,
                                     const QString& text)
    : QUndoCommand(!text.isEmpty() ? text
                   : repaired.isEmpty()
                       ? QObject::tr("Import Mesh %1").arg(QString::fromStdString(after.source))
                       : QObject::tr("Import Mesh %1 (repaired: %2)").arg(QString::fromStdString(after.source), repaired)),
      doc_(doc), before_(std::move(before)), after_(std::move(after)) {}

void ImportMeshCommand::redo() { doc_.replaceSurface(after_); }
void ImportMeshCommand::undo() { doc_.replaceSurface(before_); }

SetParametersCommand::SetParametersCommand(Document& doc, core::ProjectParameters before,
                                           core::ProjectParameters after)
    : QUndoCommand(QObject::tr("Change Parameters")), doc_(doc), before_(before), after_(after) {}

void SetParametersCommand::redo() { doc_.replaceParameters(after_); }
void SetParametersCommand::undo() { doc_.replaceParameters(before_); }

SizingEditCommand::SizingEditCommand(Document& doc, std::vector<double> before, std::vector<double> after,
                                     const QString& text)
    : doc_(doc), before_(std::move(before)), after_(std::move(after)) {
  setText(text);
}

void SizingEditCommand::redo() { doc_.replaceSizing(after_); }
void SizingEditCommand::undo() { doc_.replaceSizing(before_); }

}  // namespace cw::commands
