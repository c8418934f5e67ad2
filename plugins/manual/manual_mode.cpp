#include "plugins/manual/manual_mode.h"

#include "commands/document.h"
#include "commands/live_solver.h"
#include "core/solver/embedding_surface.h"
#include "core/solver/network_queries.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "plugins/manual/manual_gesture.h"
#include "plugins/manual/manual_panel.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cw::plugins {

namespace {

// A press that moves less than this (pixels) selects without moving: the hand shakes a little.
constexpr int kDragThresholdPixels = 4;

}  // namespace

ManualMode::ManualMode() = default;
ManualMode::~ManualMode() = default;

const core::Network& ManualMode::network() const { return context_->document->network(); }

double ManualMode::surfaceScale() const {
  auto s = context_ && context_->document ? context_->document->surface() : nullptr;
  return s ? s->scale() : 1.0;
}

void ManualMode::activate(ModeContext& context) {
  context_ = &context;
  if (context.solver)
    connections_.push_back(connect(context.solver, &commands::LiveSolver::stepped, this, &ManualMode::onSolverStepped));
  connections_.push_back(connect(context.document->undoStack(), &QUndoStack::indexChanged, this,
                                 &ManualMode::onUndoIndexChanged));
  connections_.push_back(connect(context.document, &commands::Document::documentReset, this, [this] {
    stopSolver(false);
    select(std::nullopt);
    emit networkEdited();
  }));
  connections_.push_back(connect(context.document, &commands::Document::meshChanged, this, [this] {
    stopSolver(false);
    select(std::nullopt);
  }));
  if (panel_) panel_->refresh();
  updateHighlight();
}

void ManualMode::deactivate() {
  settle();
  for (auto& c : connections_) disconnect(c);
  connections_.clear();
  gesture_.reset();
  pendingConnect_.reset();
  if (context_ && context_->setHighlight) context_->setHighlight({});
  context_ = nullptr;
}

QWidget* ManualMode::panel() {
  if (!panel_) panel_ = new ManualPanel(*this);
  return panel_;
}

void ManualMode::status(const QString& text) const {
  if (context_ && context_->showStatus) context_->showStatus(text);
}

std::vector<std::vector<Eigen::Vector3d>> ManualMode::positions() const {
  std::vector<std::vector<Eigen::Vector3d>> out;
  auto surface = context_->document->surface();
  if (!surface) return out;
  core::LimitSurfaceEmbedding emb(*surface);
  for (const auto& c : network().curves()) out.push_back(core::curvePositions(emb, c));
  return out;
}

std::vector<int> ManualMode::activeSetAround(const std::vector<int>& curves) const {
  const auto pos = positions();
  const double d = neighbourhood_ > 0 ? neighbourhood_ : 0.1 * surfaceScale();
  std::vector<int> out;
  for (int c : curves) {
    const auto n = core::editNeighbourhood(network(), pos, c, d);
    out.insert(out.end(), n.begin(), n.end());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void ManualMode::setTool(Tool tool) {
  tool_ = tool;
  pendingConnect_.reset();
  updateHighlight();
}

void ManualMode::setLibraryCurve(int index) { libraryCurve_ = index; }

void ManualMode::setNeighbourhoodDistance(double distance) { neighbourhood_ = distance; }

void ManualMode::select(std::optional<int> curve) {
  if (curve && (*curve < 0 || *curve >= network().curveCount())) curve.reset();
  if (curve == selected_) return;
  selected_ = curve;
  updateHighlight();
  emit selectionChanged();
}

bool ManualMode::solving() const {
  if (!context_ || !context_->solver || !context_->solver->isRunning() || !solverOurs_) return false;
  const auto s = context_->solver->latestSnapshot();
  return !s || !s->converged;
}

// --- actions and the solver -------------------------------------------------------------

void ManualMode::beginAction(const QString& text) {
  settle();
  before_ = network();
  actionText_ = text;
}

void ManualMode::applyLive(const core::Network& n) {
  context_->document->setNetworkLive(n);
  emit networkEdited();
}

void ManualMode::commitAction() {
  if (!before_) return;
  // Pulls belong to the gesture, not to the design.
  if (!network().pulls().empty()) {
    core::Network n = network();
    n.setPulls({});
    context_->document->setNetworkLive(n);
  }
  context_->document->commitNetworkEdit(*before_, actionText_);
  before_.reset();
  emit networkEdited();
}

void ManualMode::restartSolver(const std::vector<int>& around) {
  if (!context_->solver) return;
  stopSolver(true);
  active_ = activeSetAround(around);
  updateHighlight();
  if (active_.empty() || network().curveCount() == 0) return;
  try {
    context_->solver->start(context_->document->surface(), network(), active_);
    solverOurs_ = true;
  } catch (const core::InputError& e) {
    status(tr("Solver: %1").arg(QString::fromUtf8(e.what())));
  }
}

void ManualMode::stopSolver(bool keepResult) {
  if (!context_ || !context_->solver) return;
  const bool wasOurs = solverOurs_ && context_->solver->isRunning();
  context_->solver->stop();
  solverOurs_ = false;
  if (!keepResult || !wasOurs) return;
  if (auto snap = context_->solver->latestSnapshot()) {
    core::Network n = snap->network;
    if (!before_) n.setPulls({});
    if (!(n == network())) context_->document->setNetworkLive(n);
    if (!before_) context_->document->amendLastNetworkEdit();
  }
}

void ManualMode::settle() { stopSolver(true); }

bool ManualMode::relax(const std::vector<int>& curves) {
  if (!context_ || !context_->solver || before_) return false;  // not active, or inside an action
  restartSolver(curves);
  return context_->solver->isRunning();
}

void ManualMode::onSolverStepped() {
  if (!context_ || !solverOurs_ || !context_->solver->isRunning()) return;  // a stale notification
  const auto snap = context_->solver->latestSnapshot();
  if (!snap) return;
  context_->document->setNetworkLive(snap->network);
  // Relaxation after an action belongs to that action.
  if (!before_) context_->document->amendLastNetworkEdit();
  emit solverProgress(snap->iteration, snap->energy, snap->iterationsPerSecond, snap->converged);
}

void ManualMode::onUndoIndexChanged() {
  // Undo, redo or a click in the history: whatever the solver computes now is about a network
  // that no longer is the document's.
  if (before_) return;  // our own commit
  if (context_->solver && solverOurs_) {
    context_->solver->stop();
    solverOurs_ = false;
  }
  if (selected_ && *selected_ >= network().curveCount()) select(std::nullopt);
  active_.clear();
  updateHighlight();
  emit networkEdited();
}

void ManualMode::updateHighlight() {
  if (!context_ || !context_->setHighlight) return;
  NetworkHighlight h;
  h.selected = selected_;
  h.active = active_;
  h.preview = preview_;
  h.previewClosed = previewClosed_;
  if (pendingConnect_) {
    const auto pos = positions();
    const int c = pendingConnect_->first;
    if (c < static_cast<int>(pos.size()))
      h.marker = core::pointAtParameter(network().curve(c), pos[c], pendingConnect_->second);
  }
  context_->setHighlight(h);
}

// --- pointer events ---------------------------------------------------------------------

bool ManualMode::press(const ViewEvent& e) {
  if (e.button != Qt::LeftButton || !context_ || e.modifiers & (Qt::AltModifier | Qt::ControlModifier)) return false;
  auto surface = context_->document->surface();
  if (!surface) return false;
  const bool onCurve = e.curve >= 0 && e.curve < network().curveCount();
  if (!onCurve && !e.hit) return false;  // the background: the camera orbits

  gesture_ = std::make_unique<Gesture>();
  Gesture& g = *gesture_;
  g.tool = tool_;
  g.pressPoint = onCurve ? e.curvePosition : e.position;
  g.dragPoint = g.pressPoint;
  g.pressScreen = e.screenPos;
  g.viewDirection = e.viewDirection;
  if (onCurve) {
    g.curve = e.curve;
    const auto pos = positions();
    g.t = core::nearestCurveParameter(network().curve(e.curve), pos[e.curve], e.curvePosition);
  }

  switch (tool_) {
    case Tool::Place:
      return true;  // placed on release, sized by the drag
    case Tool::Extrude:
      if (!onCurve) { gesture_.reset(); status(tr("Extrude: press on a curve")); return true; }
      return true;
    case Tool::Select:
      // Selecting is not an edit: the move (its undo step and the solver) starts with the drag.
      select(onCurve ? std::optional<int>(e.curve) : std::nullopt);
      if (!onCurve) { gesture_.reset(); return true; }
      return true;
    case Tool::Rotate:
    case Tool::Scale: {
      const int c = onCurve ? e.curve : selected_.value_or(-1);
      if (c < 0) { gesture_.reset(); status(tr("Press on a curve")); return true; }
      g.curve = c;
      select(c);
      beginAction(tool_ == Tool::Rotate ? tr("Rotate Curve") : tr("Scale Curve"));
      g.startPositions = positions()[c];
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : g.startPositions) mean += p;
      mean /= static_cast<double>(g.startPositions.size());
      const core::ClosestPoint cp = surface->closestPoint(mean);
      g.centre = cp.position;
      g.normal = surface->evaluate(cp.point).normal;
      g.startScale = network().curve(c).targetScale.value_or(network().curve(c).scale);
      restartSolver({c});
      return true;
    }
    case Tool::Connect: {
      const double t = g.t;  // a click, not a gesture: nothing follows it
      gesture_.reset();
      if (!onCurve) status(tr("Connect: click a point on a curve"));
      else clickToConnect(e.curve, t);
      return true;
    }
    case Tool::Pin:
      gesture_.reset();
      if (!onCurve) status(tr("Pin: click a point on a curve"));
      else clickToPin(e.curve, e.curvePosition);
      return true;
  }
  return false;
}

bool ManualMode::drag(const ViewEvent& e) {
  if (!gesture_ || !context_) return false;
  Gesture& g = *gesture_;
  if (e.hit) g.dragPoint = e.position;
  auto* solver = context_->solver;
  switch (g.tool) {
    case Tool::Place:
      updatePlacePreview();
      break;
    case Tool::Select:
      if (!g.moving && (e.screenPos - g.pressScreen).manhattanLength() < kDragThresholdPixels) break;
      if (!g.moving) {
        g.moving = true;
        beginAction(tr("Move Curve"));
        restartSolver({g.curve});
      }
      if (e.hit && solver) solver->setPulls({core::Pull{g.curve, g.t, e.position}});
      break;
    case Tool::Rotate: {
      if (!e.hit || !solver) break;
      // The angle swept around the curve's centre, in its tangent plane.
      auto planar = [&](const Eigen::Vector3d& p) {
        Eigen::Vector3d d = p - g.centre;
        return (d - d.dot(g.normal) * g.normal).eval();
      };
      const Eigen::Vector3d a = planar(g.pressPoint), b = planar(e.position);
      if (a.norm() < 1e-12 || b.norm() < 1e-12) break;
      const double angle = std::atan2(a.cross(b).dot(g.normal), a.dot(b));
      const Eigen::AngleAxisd r(angle, g.normal);
      std::vector<core::Pull> pulls;
      const core::EmbeddedCurve& c = network().curve(g.curve);
      for (int i = 0; i < c.rest.vertexCount(); ++i)
        pulls.push_back({g.curve, c.rest.arcLength[i], g.centre + r * (g.startPositions[i] - g.centre)});
      solver->setPulls(std::move(pulls));
      break;
    }
    case Tool::Scale: {
      if (!solver) break;
      const double factor = std::exp((g.pressScreen.y() - e.screenPos.y()) / 150.0);
      const double target = g.startScale * factor;
      const int c = g.curve;
      solver->postEdit([c, target](core::Network& n) { n.setTargetScale(c, target); });
      break;
    }
    default:
      break;
  }
  return true;
}

bool ManualMode::release(const ViewEvent& e) {
  if (!gesture_ || !context_) return false;
  if (e.hit) gesture_->dragPoint = e.position;
  const Tool t = gesture_->tool;
  switch (t) {
    case Tool::Place:
    case Tool::Extrude:
      preview_.clear();
      placeCurve(e, t == Tool::Extrude);
      updateHighlight();
      break;
    case Tool::Select:
      if (!gesture_->moving) break;  // a click: selected, nothing to commit
      [[fallthrough]];
    case Tool::Rotate:
      // The curve stays where it was let go (section 4.2: edited curves lock again). Relaxing
      // on without the pull would let it drift back toward where the residual bending energy
      // of a curved surface is lowest, undoing the move.
      stopSolver(true);
      commitAction();
      active_.clear();
      updateHighlight();
      break;
    case Tool::Scale:
      stopSolver(true);
      commitAction();
      restartSolver({gesture_->curve});  // grow or shrink on to the new target scale
      break;
    default:
      break;
  }
  gesture_.reset();
  return true;
}

bool ManualMode::key(int qtKey, Qt::KeyboardModifiers) {
  if (!context_) return false;
  switch (qtKey) {
    case Qt::Key_Delete:
    case Qt::Key_Backspace:
      if (!selected_) return false;
      deleteSelected();
      return true;
    case Qt::Key_Escape:
      pendingConnect_.reset();
      select(std::nullopt);
      return true;
    case Qt::Key_L:
      if (!selected_) return false;
      setSelectedLocked(!network().isLocked(*selected_));
      return true;
    default:
      return false;
  }
}

}  // namespace cw::plugins
