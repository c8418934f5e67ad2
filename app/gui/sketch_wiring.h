#pragma once
#include "plugins/layout_mode.h"
#include "views/sketch_display.h"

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
  /** Samples the document's sketch and fills its patches again, then draws. */
  void refresh();

private:
  commands::Document& doc_;
  views::SurfaceView& view_;
  /** Draws the kept sketch with the current highlight. */
  void draw();

  plugins::SketchHighlight highlight_;
  views::SketchDisplay base_;  ///< the document's sketch as drawn: curves, connections, patches
};

}  // namespace cw::app
