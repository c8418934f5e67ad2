#include "app/gui/window_layout.h"

#include <QDockWidget>
#include <QFrame>
#include <QMainWindow>
#include <QScrollArea>
#include <QSettings>
#include <algorithm>

namespace cw::app {

namespace {

// Side columns: this share of the window's width each, within these bounds (pixels). At
// 1280 px the view keeps about half of the width.
constexpr double kSideShare = 0.24;
constexpr int kSideMinimum = 280;
constexpr int kSideMaximum = 420;
// The right column's rows: Properties/Mode, Solver Energy, Analysis/Print (shares of the height).
constexpr double kModeRowShare = 0.38;
constexpr double kEnergyRowShare = 0.17;
constexpr double kAnalysisRowShare = 0.45;
// The left column: the library above the undo history.
constexpr double kLibraryRowShare = 0.7;
// Bumped when the docks change, so an old saved layout is not applied to new docks.
constexpr int kLayoutVersion = 1;

QDockWidget* dock(QMainWindow& w, const char* name) { return w.findChild<QDockWidget*>(QString::fromLatin1(name)); }

}  // namespace

QScrollArea* scrollingDockContent(QWidget* content) {
  auto* scroll = new QScrollArea;
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  if (content) scroll->setWidget(content);
  return scroll;
}

void applyDefaultDockSizes(QMainWindow& w) {
  const int side = std::clamp(static_cast<int>(kSideShare * w.width()), kSideMinimum, kSideMaximum);
  const int height = std::max(1, w.height());
  QList<QDockWidget*> columns, rightRows, leftRows;
  QList<int> widths, rightHeights, leftHeights;
  auto add = [](QList<QDockWidget*>& docks, QList<int>& sizes, QDockWidget* d, int size) {
    if (d && !d->isHidden()) docks << d, sizes << size;  // isVisible is false before the window shows
  };
  add(columns, widths, dock(w, "curveLibraryDock"), side);
  add(columns, widths, dock(w, "propertiesDock"), side);
  add(rightRows, rightHeights, dock(w, "propertiesDock"), static_cast<int>(kModeRowShare * height));
  add(rightRows, rightHeights, dock(w, "energyDock"), static_cast<int>(kEnergyRowShare * height));
  add(rightRows, rightHeights, dock(w, "analysisDock"), static_cast<int>(kAnalysisRowShare * height));
  add(leftRows, leftHeights, dock(w, "curveLibraryDock"), static_cast<int>(kLibraryRowShare * height));
  add(leftRows, leftHeights, dock(w, "undoHistoryDock"), static_cast<int>((1 - kLibraryRowShare) * height));
  w.resizeDocks(columns, widths, Qt::Horizontal);
  w.resizeDocks(rightRows, rightHeights, Qt::Vertical);
  w.resizeDocks(leftRows, leftHeights, Qt::Vertical);
}

void saveWindowSession(const QMainWindow& w) {
  QSettings s;
  s.setValue("window/geometry", w.saveGeometry());
  s.setValue("window/state", w.saveState(kLayoutVersion));
}

bool restoreWindowSession(QMainWindow& w) {
  QSettings s;
  const QByteArray geometry = s.value("window/geometry").toByteArray();
  const QByteArray state = s.value("window/state").toByteArray();
  if (geometry.isEmpty() || state.isEmpty()) return false;
  return w.restoreGeometry(geometry) && w.restoreState(state, kLayoutVersion);
}

}  // namespace cw::app
