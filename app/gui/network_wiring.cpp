#include "app/gui/network_wiring.h"

#include "commands/document.h"
#include "commands/live_solver.h"
#include "core/surface/limit_surface.h"
#include "views/network_display.h"
#include "views/plot_widget.h"
#include "views/surface_view.h"

#include <QLabel>

namespace cw::app {

NetworkWiring::NetworkWiring(commands::Document& doc, commands::LiveSolver& solver, views::SurfaceView& view,
                             views::PlotWidget& energyPlot, QLabel& solverStatus, QObject* parent)
    : QObject(parent), doc_(doc), solver_(solver), view_(view), plot_(energyPlot), status_(solverStatus) {
  plot_.setTitle(tr("Network energy per iteration (log scale)"));
  plot_.setAxisLabels(tr("iteration"), tr("energy"));
  plot_.setLogY(true);
  plot_.setSeries({{tr("energy"), QColor(200, 60, 40), views::PlotWidget::Style::Line, {}, {}}});
  connect(&doc_, &commands::Document::networkChanged, this, &NetworkWiring::onNetworkChanged);
  connect(&doc_, &commands::Document::documentReset, this, &NetworkWiring::refresh);
  connect(&doc_, &commands::Document::parametersChanged, this, &NetworkWiring::refresh);
  connect(&solver_, &commands::LiveSolver::stepped, this, &NetworkWiring::onStepped);
  // The solver's own refusals and failures: shown where its rate and energy are.
  connect(&solver_, &commands::LiveSolver::stalled, this,
          [this](const QString& why) { status_.setText(tr("solver stopped: %1").arg(why)); });
  connect(&solver_, &commands::LiveSolver::editFailed, this,
          [this](const QString& why) { status_.setText(tr("edit refused: %1").arg(why)); });
  connect(&solver_, &commands::LiveSolver::failed, this,
          [this](const QString& why) { status_.setText(tr("solver failed: %1").arg(why)); });
  // A frame has the cores while the renderer draws it: on two cores with a software renderer
  // the drag's snapshots drawn went from 23-26 to 28.5-30 a second, for a quarter of the solver's
  // steps (docs/benchmarks.md, "The workstation while the live solver runs"); with a GPU the
  // hold is the moment the swap waits for it.
  connect(&view_, &views::SurfaceView::frameSubmitted, this, [this] { solver_.holdSteps(true); });
  connect(&view_, &views::SurfaceView::frameShown, this, [this] { solver_.holdSteps(false); });
}

void NetworkWiring::setHighlight(const plugins::NetworkHighlight& highlight) {
  highlight_ = highlight;
  draw();
}

void NetworkWiring::refresh() {
  points_.clear();
  draw();
}

void NetworkWiring::onNetworkChanged(const commands::NetworkChange& change) {
  if (change.whole) points_.clear();
  for (int c : change.moved)
    if (c < static_cast<int>(points_.size())) points_[c].clear();
  draw();
}

void NetworkWiring::draw() {
  auto surface = doc_.surface();
  const core::Network& network = doc_.network();
  lastEvaluated_ = lastTakenFromSolver_ = 0;
  if (!surface || network.curveCount() == 0 || network.faceCount() != surface->faceCount()) {
    views::NetworkDisplay none;
    none.marker = highlight_.marker;
    if (!highlight_.preview.empty())
      none.curves.push_back({highlight_.preview, highlight_.previewClosed, views::CurveState::Preview});
    if (surface) none.radius = network.parameters().rodRadius;
    view_.setNetwork(none);
    return;
  }
  const double radius = network.parameters().rodRadius;
  if (surface != pointsSurface_ || radius != pointsRadius_ || static_cast<int>(points_.size()) != network.curveCount()) {
    points_.assign(network.curveCount(), {});
    pointsSurface_ = surface;
    pointsRadius_ = radius;
  }
  // Curves the live solver moved come with their points evaluated on its worker; the rest (an
  // edit, an undo, a new surface) are evaluated here.
  for (int c = 0; c < network.curveCount(); ++c)
    if (points_[c].empty()) {
      if (const auto fromSolver = solver_.displayPointsFor(c, network.curve(c), surface.get(), radius)) {
        points_[c] = *fromSolver;
        ++lastTakenFromSolver_;
        continue;
      }
      points_[c] = views::displayPoints(network.curve(c), *surface, radius);
      ++lastEvaluated_;
    }
  views::NetworkHighlight h;
  h.selected = highlight_.selected;
  h.active.insert(highlight_.active.begin(), highlight_.active.end());
  h.marker = highlight_.marker;
  h.preview = highlight_.preview;
  h.previewClosed = highlight_.previewClosed;
  view_.setNetwork(views::composeNetworkDisplay(network, points_, h, radius));
}

void NetworkWiring::onStepped() {
  const auto snap = solver_.latestSnapshot();
  if (!snap) return;
  // A new solve starts its own curve.
  if (snap->iteration < lastIteration_ || lastIteration_ < 0) plot_.clear();
  if (snap->iteration != lastIteration_) plot_.appendPoint(0, snap->iteration, snap->energy);
  lastIteration_ = snap->iteration;
  status_.setText(snap->converged ? tr("solver settled, E = %1").arg(snap->energy, 0, 'g', 4)
                                  : tr("%1 it/s  E = %2").arg(snap->iterationsPerSecond, 0, 'f', 1).arg(snap->energy, 0, 'g', 4));
}

}  // namespace cw::app
