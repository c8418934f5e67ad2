#include "commands/document.h"
#include "commands/network_commands.h"
#include "core/solver/network_queries.h"
#include "core/util/input_error.h"

namespace cw::commands {

void Document::setNetworkLive(const core::Network& network) {
  if (network.faceCount() != project_.mesh.faceCount())
    throw core::InputError("the network belongs to a surface with " + std::to_string(network.faceCount()) +
                           " faces, the project's has " + std::to_string(project_.mesh.faceCount()));
  replaceNetwork(network);
}

void Document::commitNetworkEdit(const core::Network& before, const QString& text) {
  if (before == project_.network) return;
  undo_.push(new NetworkEditCommand(*this, before, project_.network, text));
}

bool Document::amendLastNetworkEdit() {
  if (undo_.index() == 0 || undo_.index() != undo_.count()) return false;
  // The stack only hands out const commands; this one is ours and still on top.
  auto* top = dynamic_cast<const NetworkEditCommand*>(undo_.command(undo_.index() - 1));
  if (!top || top->after() == project_.network) return false;
  const bool wasClean = undo_.isClean();
  const_cast<NetworkEditCommand*>(top)->setAfter(project_.network);
  if (wasClean) {
    // The saved file holds the earlier "after": the document now differs from it.
    dirtyWithoutUndo_ = true;
    emit modifiedChanged(true);
  }
  return true;
}

void Document::replaceNetwork(const core::Network& network) {
  NetworkChange change;
  if (auto moved = core::movedCurves(project_.network, network)) {
    change.whole = false;
    change.moved = std::move(*moved);
  }
  project_.network = network;
  emit networkChanged(change);
}

}  // namespace cw::commands
