#pragma once
#include <QByteArray>

class QMainWindow;
class QScrollArea;
class QWidget;

namespace cw::app {

/** A dock's content inside a frameless, resizable scroll area: the panel then scrolls when it
 *  holds more than the dock shows, instead of asking the window to grow. */
QScrollArea* scrollingDockContent(QWidget* content);

/** The default dock sizes for the window's current size: the side columns a fixed share of the
 *  width (so the 3D view stays the largest area), the Analysis dock taller than the others on
 *  its side. Docks are found by object name; missing ones are skipped. */
void applyDefaultDockSizes(QMainWindow& window);

/** Window geometry and dock layout between sessions (QSettings). restore returns false when
 *  nothing was saved or what was saved does not fit this version's docks. */
void saveWindowSession(const QMainWindow& window);
bool restoreWindowSession(QMainWindow& window);

}  // namespace cw::app
