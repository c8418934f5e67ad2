// The Deformable Packing mode: seeding on a worker, growth in the live solver, connecting.
#include "commands/document.h"
#include "commands/live_solver.h"
#include "core/solver/contact_connections.h"
#include "core/solver/embedding_surface.h"
#include "core/solver/pack_surface.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "plugins/packing/packing_mode.h"

#include <QMetaObject>
#include <QPointer>

namespace cw::plugins {

/** What the seeding worker hands back: the network with the new curves, or why not. */
struct PackingMode::SeedResult {
  std::optional<core::Network> network;
  int kept = 0;
  QString error;
};

namespace {

/** The packing's options from the mode's settings and the document. */
core::PackSurfaceOptions packOptions(const PackingMode::Settings& s, const commands::Document& doc) {
  core::PackSurfaceOptions o;
  o.curves = s.count;
  o.coverage = s.coverage;
  o.seed = s.seed;
  o.orientation = s.orientation;
  o.iterations = 0;
  if (s.useSizing) o.sizing = doc.sizing();
  if (s.density > 0) {
    if (o.sizing.empty()) throw core::InputError("a density needs painted sizes (they say how many curves fit)");
    o.density = s.density;
  }
  for (const PackingMode::MixEntry& m : s.mix) {
    if (m.libraryIndex < 0 || m.libraryIndex >= doc.library().size())
      throw core::InputError("the mix names library curve " + std::to_string(m.libraryIndex) + ", which is gone");
    o.shapes.push_back(core::packShapeFromLibrary(doc.library().curves[m.libraryIndex], m.weight));
  }
  // The document's rod and barrier range, as the packing gives them: over the diagonal.
  const double diagonal = doc.surface()->scale();
  o.rodRadius = doc.network().parameters().rodRadius / diagonal;
  o.dMax = doc.network().parameters().dMax / diagonal;
  if (doc.network().curveCount() > 0) o.keepOuts = doc.network();
  return o;
}

}  // namespace

void PackingMode::joinSeedWorker() {
  if (seedWorker_.joinable()) seedWorker_.join();
}

void PackingMode::seed() {
  if (!context_ || seeding() || !document()->surface()) return;
  settle();
  core::PackSurfaceOptions o;
  try {
    o = packOptions(settings_, *document());
  } catch (const core::InputError& e) {
    status(tr("Seed: %1").arg(QString::fromUtf8(e.what())));
    emit failed(QString::fromUtf8(e.what()));
    return;
  }
  joinSeedWorker();
  *seedDone_ = false;
  seedWanted_ = std::make_shared<std::atomic<bool>>(true);
  auto done = seedDone_;
  auto wanted = seedWanted_;
  QPointer<PackingMode> self(this);
  status(tr("Seeding %1 curves…").arg(settings_.count));
  seedWorker_ = std::thread([self, done, wanted, o, mesh = document()->mesh()] {
    auto result = std::make_shared<SeedResult>();
    // Progress goes to the panel queued; a cancel (wanted false) stops the darts.
    const core::PackProgressFraction progress = [self, wanted](double f) {
      if (*wanted && self)
        QMetaObject::invokeMethod(self.data(), [self, wanted, f] {
          if (self && *wanted) emit self->seedProgress(f);
        }, Qt::QueuedConnection);
      return wanted->load();
    };
    try {
      if (std::optional<core::PackSurfaceSetup> set = core::makePackSurface(mesh, o, progress)) {
        result->kept = set->keptCurves;
        result->network = std::move(set->network);
      }
    } catch (const core::InputError& e) {
      result->error = QString::fromUtf8(e.what());
    } catch (const std::exception& e) {  // nothing may leave a worker thread
      result->error = QString::fromUtf8(e.what());
    }
    *done = true;
    if (*wanted && self)
      QMetaObject::invokeMethod(self.data(), [self, wanted, result] {
        if (self && *wanted) self->onSeeded(result);
      }, Qt::QueuedConnection);
  });
  emit stateChanged();
}

void PackingMode::cancelSeeding() {
  if (!seeding()) return;
  *seedWanted_ = false;
  status(tr("Seeding cancelled."));
  emit stateChanged();
}

void PackingMode::onSeeded(std::shared_ptr<SeedResult> r) {
  joinSeedWorker();
  if (!context_) return;
  if (!r->network) {
    status(tr("Seeding failed: %1").arg(r->error));
    emit failed(r->error);
    emit stateChanged();
    return;
  }
  // The curves that were there stay where they are: locked, they are packed around.
  for (int i = 0; i < r->kept; ++i) r->network->setLocked(i, true);
  const core::Network before = document()->network();
  document()->setNetworkLive(*r->network);
  const int added = r->network->curveCount() - r->kept;
  paused_ = false;
  document()->commitNetworkEdit(before, tr("Seed packing (%1 curves)").arg(added));
  status(tr("Seeded %1 curves around %2 kept ones.").arg(added).arg(r->kept));
  emit seeded(added);
  emit stateChanged();
}

void PackingMode::grow() {
  if (!context_ || !context_->solver || growing_ || seeding()) return;
  commands::Document& doc = *context_->document;
  auto surface = doc.surface();
  if (!surface || doc.network().curveCount() == 0) return;
  std::vector<int> active;
  for (int i = 0; i < doc.network().curveCount(); ++i)
    if (!doc.network().isLocked(i)) active.push_back(i);
  if (active.empty()) {
    status(tr("Every curve is locked: nothing to grow."));
    return;
  }
  auto growth = std::make_shared<core::PackGrowth>(*surface, settings_.useSizing ? doc.sizing() : std::vector<double>{},
                                                   active, settings_.until, settings_.maxIterations);
  try {
    context_->solver->start(surface, doc.network(), active, {},
                            [growth, surface](core::NetworkSolver& solver, const core::StepReport&, int iteration) {
                              return growth->afterStep(solver, iteration);
                            });
  } catch (const core::InputError& e) {
    status(tr("Grow: %1").arg(QString::fromUtf8(e.what())));
    return;
  }
  growthBefore_ = doc.network();
  growing_ = true;
  growthIterations_ = 0;
  status(tr("Growing %1 curves…").arg(active.size()));
  emit stateChanged();
}

void PackingMode::onSolverStepped() {
  if (!context_ || !growing_) return;
  const auto snap = context_->solver->latestSnapshot();
  if (!snap) return;
  context_->document->setNetworkLive(snap->network);
  growthIterations_ = snap->iteration;
  emit growthProgress(snap->iteration, snap->energy, coverage(), snap->converged);
  if (snap->converged) finishGrowth(true);
}

void PackingMode::pause() { finishGrowth(false); }

void PackingMode::settle() {
  if (growing_) finishGrowth(false);
}

void PackingMode::finishGrowth(bool settled) {
  if (!growing_ || !context_) return;
  context_->solver->stop();
  growing_ = false;
  paused_ = !settled;
  if (auto snap = context_->solver->latestSnapshot()) context_->document->setNetworkLive(snap->network);
  const core::Network before = std::move(*growthBefore_);
  growthBefore_.reset();
  context_->document->commitNetworkEdit(before, tr("Grow packing (%1 iterations)").arg(growthIterations_));
  const int touching = touchingPairs();
  status(settled ? tr("The packing settled after %1 iterations; %2 pairs of curves touch.")
                       .arg(growthIterations_)
                       .arg(touching)
                 : tr("Paused after %1 iterations.").arg(growthIterations_));
  emit stateChanged();
}

double PackingMode::coverage() const {
  auto surface = document() ? document()->surface() : nullptr;
  if (!surface || document()->network().curveCount() == 0) return 0.0;
  uniformSize();  // computes the surface's area once
  return surfaceArea_ > 0 ? core::packCoverage(document()->network(), 0, surfaceArea_) : 0.0;
}

int PackingMode::touchingPairs() const {
  auto surface = document() ? document()->surface() : nullptr;
  if (!surface) return 0;
  const core::Network& n = document()->network();
  return int(core::contactConnections(core::LimitSurfaceEmbedding(*surface), n, n.parameters().dMax).size());
}

int PackingMode::connectContacts() {
  auto surface = document() ? document()->surface() : nullptr;
  if (!surface || seeding()) return 0;
  settle();
  const core::Network before = document()->network();
  const auto found = core::contactConnections(core::LimitSurfaceEmbedding(*surface), before, before.parameters().dMax);
  if (found.empty()) {
    status(tr("No curves touch: nothing to connect."));
    return 0;
  }
  core::Network after = before;
  try {
    for (const core::Connection& c : found) after.addConnection(c);
  } catch (const core::InputError& e) {
    status(tr("Connect: %1").arg(QString::fromUtf8(e.what())));
    return 0;
  }
  document()->setNetworkLive(after);
  document()->commitNetworkEdit(before, tr("Connect %1 contacts").arg(found.size()));
  status(tr("Connected %1 pairs of touching curves.").arg(found.size()));
  emit stateChanged();
  return int(found.size());
}

}  // namespace cw::plugins
