#pragma once
#include "core/solver/network.h"

#include <QUndoCommand>

namespace cw::commands {

class Document;

/** One action on the network (placing, dragging, connecting, pinning, locking, deleting...):
 *  the whole network before and after it, so undo and redo never re-run the solver. The
 *  networks are small (a few thousand surface points), so whole copies are the simple and
 *  safe choice. */
class NetworkEditCommand : public QUndoCommand {
public:
  enum { Id = 0x4e45 };
  NetworkEditCommand(Document& doc, core::Network before, core::Network after, const QString& text);
  void redo() override;
  void undo() override;
  int id() const override { return Id; }

  const core::Network& after() const { return after_; }
  /** The solver settled further after the action: the action's result is the settled one. */
  void setAfter(core::Network after) { after_ = std::move(after); }

private:
  Document& doc_;
  core::Network before_, after_;
};

}  // namespace cw::commands
