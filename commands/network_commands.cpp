#include "commands/network_commands.h"

#include "commands/document.h"

namespace cw::commands {

NetworkEditCommand::NetworkEditCommand(Document& doc, core::Network before, core::Network after, const QString& text)
    : QUndoCommand(text), doc_(doc), before_(std::move(before)), after_(std::move(after)) {}

void NetworkEditCommand::redo() { doc_.replaceNetwork(after_); }
void NetworkEditCommand::undo() { doc_.replaceNetwork(before_); }

}  // namespace cw::commands
