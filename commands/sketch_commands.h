#pragma once
#include "core/sketch/sketch.h"

#include <QUndoCommand>

namespace cw::commands {

class Document;

/** One sketch action (a stroke, a move, an iron stroke, a drag, a delete): the whole sketch
 *  before and after, so undo and redo are exact and never recompute a fit. */
class SketchEditCommand : public QUndoCommand {
public:
  SketchEditCommand(Document& doc, core::Sketch before, core::Sketch after, const QString& text);
  void redo() override;
  void undo() override;

private:
  Document& doc_;
  core::Sketch before_, after_;
};

}  // namespace cw::commands
