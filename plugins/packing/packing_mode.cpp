// The Deformable Packing mode: activation and the sizing brush.
#include "plugins/packing/packing_mode.h"

#include "commands/document.h"
#include "commands/live_solver.h"
#include "core/solver/embedding_surface.h"
#include "core/solver/pack_sphere.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "plugins/packing/packing_panel.h"

#include <QUndoStack>
#include <algorithm>
#include <cmath>
#include <set>

namespace cw::plugins {

namespace {

/** A brush's default radius as a share of the surface's bounding-box diagonal. */
constexpr double kDefaultBrushShare = 0.08;
/** How far one dab of the Smooth brush moves a size toward its neighbours' mean. */
constexpr double kSmoothRate = 0.5;

/** The one-ring of every control vertex. */
std::vector<std::vector<int>> oneRings(const core::ControlMesh& mesh) {
  std::vector<std::set<int>> ring(mesh.vertexCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      ring[a].insert(b);
      ring[b].insert(a);
    }
  std::vector<std::vector<int>> out;
  for (const auto& r : ring) out.emplace_back(r.begin(), r.end());
  return out;
}

/** The brush's weight at distance d of radius r: 1 inside (1 - falloff) r, then a smooth step
 *  down to 0 at r. */
double brushWeight(double d, double r, double falloff) {
  if (d >= r) return 0.0;
  const double inner = (1.0 - falloff) * r;
  if (d <= inner) return 1.0;
  const double t = (d - inner) / (r - inner);
  return 1.0 - t * t * (3.0 - 2.0 * t);
}

}  // namespace

PackingMode::PackingMode() = default;

PackingMode::~PackingMode() {
  if (seedWanted_) *seedWanted_ = false;
  joinSeedWorker();
}

void PackingMode::activate(ModeContext& context) {
  context_ = &context;
  commands::Document* doc = context.document;
  if (context.solver)
    connections_.push_back(connect(context.solver, &commands::LiveSolver::stepped, this, &PackingMode::onSolverStepped));
  connections_.push_back(connect(doc->undoStack(), &QUndoStack::indexChanged, this, [this] {
    // A step of the history chosen while growing (undo and redo settle first): what the
    // solver computes now is about a network that no longer is the document's.
    if (growing_ && context_->solver) context_->solver->stop();
    growing_ = false;
    growthBefore_.reset();
    emit stateChanged();
  }));
  auto meshGone = [this] {
    if (seedWanted_) *seedWanted_ = false;
    if (growing_ && context_->solver) context_->solver->stop();
    growing_ = paused_ = false;
    growthBefore_.reset();
    neighbours_.clear();
    surfaceArea_ = 0;
    radius_ = value_ = 0;
    emit stateChanged();
  };
  connections_.push_back(connect(doc, &commands::Document::meshChanged, this, meshGone));
  connections_.push_back(connect(doc, &commands::Document::documentReset, this, meshGone));
  connections_.push_back(connect(doc, &commands::Document::sizingChanged, this, &PackingMode::stateChanged));
  if (context.showSizing) context.showSizing(true);
  emit stateChanged();
}

void PackingMode::deactivate() {
  settle();
  if (seedWanted_) *seedWanted_ = false;
  for (auto& c : connections_) disconnect(c);
  connections_.clear();
  strokeBefore_.reset();
  if (context_ && context_->showSizing) context_->showSizing(false);
  context_ = nullptr;
}

QWidget* PackingMode::panel() {
  if (!panel_) panel_ = new PackingPanel(*this);
  return panel_;
}

void PackingMode::status(const QString& s) const {
  if (context_ && context_->showStatus) context_->showStatus(s);
}

double PackingMode::uniformSize() const {
  auto surface = document() ? document()->surface() : nullptr;
  if (!surface) return 0.0;
  if (!(surfaceArea_ > 0)) surfaceArea_ = core::surfaceArea(core::LimitSurfaceEmbedding(*surface));
  return std::sqrt(settings_.coverage * surfaceArea_ / (std::max(1, settings_.count) * M_PI));
}

double PackingMode::brushValue() const { return value_ > 0 ? value_ : uniformSize(); }

void PackingMode::fillSizing() {
  if (!document() || document()->mesh().empty()) return;
  try {
    document()->setSizing(std::vector<double>(document()->mesh().vertexCount(), brushValue()), tr("Fill sizes"));
  } catch (const core::InputError& e) {
    status(tr("Fill: %1").arg(QString::fromUtf8(e.what())));
  }
}

void PackingMode::clearSizing() {
  if (document()) document()->setSizing({}, tr("Clear sizes"));
}

// --- the brush ----------------------------------------------------------------------------

bool PackingMode::press(const ViewEvent& e) {
  if (brush_ == Brush::None || e.button != Qt::LeftButton || !e.hit || !context_) return false;
  if (e.modifiers & (Qt::AltModifier | Qt::ControlModifier)) return false;  // the camera's
  commands::Document& doc = *context_->document;
  if (doc.mesh().empty() || seeding()) return false;
  settle();
  strokeBefore_ = doc.sizing();
  if (neighbours_.empty()) neighbours_ = oneRings(doc.mesh());
  if (!(radius_ > 0)) radius_ = kDefaultBrushShare * doc.surface()->scale();
  dab(e.position);
  return true;
}

bool PackingMode::drag(const ViewEvent& e) {
  if (!strokeBefore_) return false;
  if (e.hit) dab(e.position);
  return true;
}

bool PackingMode::release(const ViewEvent&) {
  if (!strokeBefore_) return false;
  const std::vector<double> before = std::move(*strokeBefore_);
  strokeBefore_.reset();
  document()->commitSizingEdit(before, brush_ == Brush::Smooth ? tr("Smooth sizes") : tr("Paint sizes"));
  return true;
}

void PackingMode::dab(const Eigen::Vector3d& at) {
  commands::Document& doc = *context_->document;
  const core::ControlMesh& mesh = doc.mesh();
  std::vector<double> s = doc.sizing();
  if (s.empty()) s.assign(mesh.vertexCount(), uniformSize());  // the first stroke starts from one size
  const std::vector<double> was = s;
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    const double w = brushWeight((Eigen::Vector3d(mesh.vertices.row(v)) - at).norm(), radius_, falloff_);
    if (w <= 0) continue;
    if (brush_ == Brush::Paint) {
      s[v] += w * (brushValue() - s[v]);
    } else {
      double mean = 0;
      for (int n : neighbours_[v]) mean += was[n];
      if (!neighbours_[v].empty()) s[v] += kSmoothRate * w * (mean / double(neighbours_[v].size()) - s[v]);
    }
  }
  try {
    doc.setSizingLive(std::move(s));
  } catch (const core::InputError& e) {
    status(tr("Brush: %1").arg(QString::fromUtf8(e.what())));
  }
}

}  // namespace cw::plugins
