#include "app/gui/edit_relaxation.h"

#include "commands/document.h"
#include "commands/live_solver.h"

#include <QUndoStack>

namespace cw::app {

EditRelaxation::EditRelaxation(commands::Document& doc, commands::LiveSolver& solver, QObject* parent)
    : QObject(parent), doc_(doc), solver_(solver) {
  connect(&solver_, &commands::LiveSolver::stepped, this, &EditRelaxation::onStepped);
  connect(doc_.undoStack(), &QUndoStack::indexChanged, this, [this] {
    if (!running_ || folding_) return;
    solver_.stop();
    running_ = false;
  });
  connect(&doc_, &commands::Document::documentReset, this, [this] {
    if (running_) solver_.stop();
    running_ = false;
  });
}

bool EditRelaxation::start(const std::vector<int>& curves, QString* error) {
  settle();
  const auto surface = doc_.surface();
  if (!surface || curves.empty()) return false;
  try {
    solver_.start(surface, doc_.network(), curves);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  running_ = true;
  return true;
}

void EditRelaxation::settle() {
  if (!running_) return;
  solver_.stop();
  fold();
  running_ = false;
}

void EditRelaxation::fold() {
  const auto snap = solver_.latestSnapshot();
  if (!snap || snap->network == doc_.network()) return;
  folding_ = true;
  doc_.setNetworkLive(snap->network);
  doc_.amendLastNetworkEdit();  // the relaxation belongs to the edit that caused it
  folding_ = false;
}

void EditRelaxation::onStepped() {
  if (!running_ || !solver_.isRunning()) return;  // someone else's solve, or a stale notification
  fold();
  const auto snap = solver_.latestSnapshot();
  if (snap && snap->converged) settle();
}

}  // namespace cw::app
