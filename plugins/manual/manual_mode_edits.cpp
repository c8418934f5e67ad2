// The Manual Layout mode's discrete edits, each one undo step: what its panel and keys do.
#include "commands/document.h"
#include "core/solver/network_queries.h"
#include "core/util/input_error.h"
#include "plugins/manual/manual_mode.h"

namespace cw::plugins {

// --- panel operations -------------------------------------------------------------------

namespace {
/** Runs one discrete edit as its own undo step. */
template <typename F>
void edit(commands::Document& doc, const QString& text, F&& change, const std::function<void(const QString&)>& report) {
  core::Network before = doc.network();
  core::Network n = before;
  try {
    change(n);
    doc.setNetworkLive(n);
    doc.commitNetworkEdit(before, text);
  } catch (const core::InputError& e) {
    if (report) report(QString::fromUtf8(e.what()));
  }
}
}  // namespace

void ManualMode::deleteSelected() {
  if (!selected_ || !context_) return;
  settle();
  const int c = *selected_;
  select(std::nullopt);
  edit(*context_->document, tr("Delete Curve"), [c](core::Network& n) { n.removeCurve(c); }, context_->showStatus);
  active_.clear();
  emit networkEdited();
  updateHighlight();
}

void ManualMode::setSelectedLocked(bool locked) {
  if (!selected_ || !context_) return;
  settle();
  const int c = *selected_;
  edit(*context_->document, locked ? tr("Lock Curve") : tr("Unlock Curve"),
       [c, locked](core::Network& n) { n.setLocked(c, locked); }, context_->showStatus);
  emit networkEdited();
  updateHighlight();
}

void ManualMode::setSelectedTargetScale(double scale) {
  if (!selected_ || !context_) return;
  settle();
  const int c = *selected_;
  edit(*context_->document, tr("Scale Curve"), [c, scale](core::Network& n) { n.setTargetScale(c, scale); },
       context_->showStatus);
  restartSolver({c});
}

void ManualMode::removeConnection(int index) {
  if (!context_) return;
  settle();
  edit(*context_->document, tr("Remove Connection"), [index](core::Network& n) { n.removeConnection(index); },
       context_->showStatus);
  emit networkEdited();
}

void ManualMode::setConnectionAngle(int index, std::optional<double> radians) {
  if (!context_ || index < 0 || index >= static_cast<int>(network().connections().size())) return;
  settle();
  core::Connection k = network().connections()[index];
  k.angle = radians;
  edit(*context_->document, tr("Set Contact Angle"), [index, k](core::Network& n) { n.setConnection(index, k); },
       context_->showStatus);
  restartSolver({k.curveA, k.curveB});
}

void ManualMode::setConnectionSliding(int index, bool slideA, bool slideB) {
  if (!context_ || index < 0 || index >= static_cast<int>(network().connections().size())) return;
  settle();
  core::Connection k = network().connections()[index];
  k.slideA = slideA;
  k.slideB = slideB;
  edit(*context_->document, tr("Slide Contact"), [index, k](core::Network& n) { n.setConnection(index, k); },
       context_->showStatus);
  restartSolver({k.curveA, k.curveB});
}

void ManualMode::removePinsOfSelected() {
  if (!selected_ || !context_) return;
  settle();
  const int c = *selected_;
  edit(*context_->document, tr("Remove Pins"), [c](core::Network& n) {
    for (int i = static_cast<int>(n.pins().size()) - 1; i >= 0; --i)
      if (n.pins()[i].curve == c) n.removePin(i);
  }, context_->showStatus);
  emit networkEdited();
}

// --- click tools ----------------------------------------------------------------------------

void ManualMode::clickToConnect(int curve, double t) {
  if (!pendingConnect_ || pendingConnect_->first == curve) {
    pendingConnect_ = std::make_pair(curve, t);
    updateHighlight();
    status(tr("Connect: now click a point on another curve"));
    return;
  }
  const auto [a, ta] = *pendingConnect_;
  pendingConnect_.reset();
  beginAction(tr("Connect Curves"));
  core::Network n = network();
  try {
    core::Connection k;
    k.curveA = a;
    k.tA = ta;
    k.curveB = curve;
    k.tB = t;
    n.addConnection(k);
    applyLive(n);
    commitAction();
    restartSolver({a, curve});
  } catch (const core::InputError& err) {
    before_.reset();
    status(QString::fromUtf8(err.what()));
  }
}

void ManualMode::clickToPin(int curve, const Eigen::Vector3d& at) {
  const auto pos = positions();
  const int v = core::nearestCurveVertex(pos[curve], at);
  beginAction(tr("Pin Curve Point"));
  core::Network n = network();
  try {
    n.addPin({curve, v, n.curve(curve).points[v]});
    applyLive(n);
    commitAction();
  } catch (const core::InputError& err) {
    before_.reset();
    status(QString::fromUtf8(err.what()));
  }
}

}  // namespace cw::plugins
