#include "plugins/inspect/inspect_mode.h"

namespace cw::plugins {

void InspectMode::activate(ModeContext& context) { context_ = &context; }

void InspectMode::deactivate() { context_ = nullptr; }

bool InspectMode::press(const ViewEvent& e) {
  // Ctrl+click reads a point; a plain drag stays with the camera.
  if (!(e.modifiers & Qt::ControlModifier) || e.button != Qt::LeftButton) return false;
  if (!e.hit) {
    lastPick_.reset();
    if (context_ && context_->showStatus) context_->showStatus(QStringLiteral("No surface under the cursor"));
    return true;
  }
  lastPick_ = e.position;
  if (context_ && context_->showStatus)
    context_->showStatus(QStringLiteral("Point (%1, %2, %3)")
                             .arg(e.position.x(), 0, 'g', 6)
                             .arg(e.position.y(), 0, 'g', 6)
                             .arg(e.position.z(), 0, 'g', 6));
  return true;
}

}  // namespace cw::plugins
