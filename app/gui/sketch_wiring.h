#pragma once
#include "plugins/layout_mode.h"

#include <QObject>

namespace cw::commands { class Document; }
namespace cw::views { class SurfaceView; }

namespace cw::app {

/** Keeps the 3D view's sketch in step with the document (actions, undo, open) and with what
 *  the Sketch mode shows over it (the stroke being drawn, the planes, the selection). */
class SketchWiring : public QObject {
  Q_OBJECT
public:
  SketchWiring(commands::Document& doc, views::SurfaceView& view, QObject* parent = nullptr);
  void setHighlight(const plugins::SketchHighlight& highlight);
  void refresh();

private:
  commands::Document& doc_;
  views::SurfaceView& view_;
  plugins::SketchHighlight highlight_;
};

}  // namespace cw::app
