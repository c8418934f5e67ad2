// The Document's sketch: live changes during a tool's drag, and the undo steps.
#include "commands/document.h"
#include "commands/sketch_commands.h"
#include "core/mesh/mesh_validation.h"

namespace cw::commands {

SketchEditCommand::SketchEditCommand(Document& doc, core::Sketch before, core::Sketch after, const QString& text)
    : doc_(doc), before_(std::move(before)), after_(std::move(after)) {
  setText(text);
}

void SketchEditCommand::redo() { doc_.replaceSketch(after_); }
void SketchEditCommand::undo() { doc_.replaceSketch(before_); }

void Document::setSketchLive(core::Sketch sketch) {
  core::validateSketch(sketch);
  replaceSketch(sketch);
}

void Document::commitSketchEdit(const core::Sketch& before, const QString& text) {
  if (before == project_.sketch) return;
  undo_.push(new SketchEditCommand(*this, before, project_.sketch, text));
}

void Document::setSketch(core::Sketch sketch, const QString& text) {
  core::validateSketch(sketch);
  if (sketch == project_.sketch) return;
  undo_.push(new SketchEditCommand(*this, project_.sketch, std::move(sketch), text));
}

void Document::useSketchAsSurface(const core::ControlMesh& mesh) {
  core::validateControlMesh(mesh);
  core::MeshImportResult result;
  result.mesh = mesh;
  importMeshResult(std::move(result), QStringLiteral("sketch"), nullptr, false, tr("Use Sketch as Base Surface"));
}

void Document::replaceSketch(const core::Sketch& sketch) {
  project_.sketch = sketch;
  emit sketchChanged();
}

}  // namespace cw::commands
