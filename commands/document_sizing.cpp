// The Document's sizing field: live changes during a brush stroke, and the undo steps.
#include "commands/document.h"
#include "commands/mesh_commands.h"
#include "core/solver/sizing_field.h"

namespace cw::commands {

namespace {
void validated(const std::vector<double>& sizing, const core::ControlMesh& mesh) {
  if (!sizing.empty()) core::validateSizing(sizing, mesh.vertexCount(), "the sizing field");
}
}  // namespace

void Document::setSizingLive(std::vector<double> sizing) {
  validated(sizing, project_.mesh);
  replaceSizing(sizing);
}

void Document::commitSizingEdit(const std::vector<double>& before, const QString& text) {
  if (before == project_.sizing) return;
  undo_.push(new SizingEditCommand(*this, before, project_.sizing, text));
}

void Document::setSizing(std::vector<double> sizing, const QString& text) {
  validated(sizing, project_.mesh);
  if (sizing == project_.sizing) return;
  undo_.push(new SizingEditCommand(*this, project_.sizing, std::move(sizing), text));
}

void Document::replaceSizing(const std::vector<double>& sizing) {
  project_.sizing = sizing;
  emit sizingChanged();
}

}  // namespace cw::commands
