#pragma once
#include <QString>
#include <functional>

namespace cw::commands { class Document; }
namespace cw::views { class CurveLibraryDock; }

namespace cw::app {

/** Connects the Curve Library dock to the document: every edit the dock reports becomes a
 *  document command (a refused one goes to `report` and the dock shows the document's state
 *  again), and the document's library signals refresh the dock. */
void connectLibraryDock(views::CurveLibraryDock* dock, commands::Document* document,
                        std::function<void(const QString& title, const QString& message)> report,
                        std::function<void(const QString& message)> status);

}  // namespace cw::app
