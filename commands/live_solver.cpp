#include "commands/live_solver.h"

#include "core/solver/embedding_surface.h"
#include "core/solver/network_queries.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"

#include <QMetaObject>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

namespace cw::commands {
namespace {
constexpr std::size_t kSettleWindow = 30;
constexpr double kSettleTolerance = 1e-9;
// The least time between two `stepped` notifications: a display's frame. Dragging a curve of
// the 40-circle bunny, the solver steps some 800 times a second and the GUI thread took about
// 160 snapshots a second, evaluating each and handing it to the view, most to be overwritten
// before they were drawn.
constexpr std::chrono::milliseconds kSnapshotInterval{16};
}  // namespace

namespace {

/** The settings with a thread count left open set to leave one core to the GUI thread and the
 *  renderer: measured on two cores with a software renderer, the drag's snapshots went from 16
 *  to 19 a second and the event loop's median lateness from 100 to 79 ms with one solver
 *  thread instead of two. */
core::SolverSettings interactiveSettings(core::SolverSettings settings) {
  if (settings.threads == 0 && !std::getenv("CURVEWORK_SOLVER_THREADS"))
    settings.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) - 1);
  return settings;
}

}  // namespace

LiveSolver::LiveSolver(QObject* parent) : QObject(parent) {}

LiveSolver::~LiveSolver() { stop(); }

void LiveSolver::start(std::shared_ptr<const core::LimitSurface> surface, const core::Network& network,
                       const std::vector<int>& activeCurves, const core::SolverSettings& settings,
                       StepHook afterStep) {
  stop();
  // Built here, once, and handed to the worker: a bad start state is then an exception to the
  // caller, not a silent worker that never runs (it used to be built twice, here to check).
  WorkerState state{surface, std::make_unique<core::LimitSurfaceEmbedding>(*surface), nullptr, activeCurves,
                    interactiveSettings(settings), std::move(afterStep)};
  state.solver = std::make_unique<core::NetworkSolver>(*state.embedding, network, activeCurves, state.settings);
  {
    std::lock_guard lock(mutex_);
    pendingPulls_.reset();
    pendingEdits_.clear();
    heldTime_ = {};
    SolverSnapshot s;
    s.network = network;
    latest_ = std::move(s);
    notificationPending_ = false;
  }
  stopRequested_ = false;
  running_ = true;
  worker_ = std::thread(&LiveSolver::run, this, std::move(state));
}

void LiveSolver::stop() {
  {
    std::lock_guard lock(mutex_);
    stopRequested_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
  running_ = false;
}

void LiveSolver::setPulls(std::vector<core::Pull> pulls) {
  {
    std::lock_guard lock(mutex_);
    pendingPulls_ = std::move(pulls);
  }
  wake_.notify_all();
}

void LiveSolver::postEdit(std::function<void(core::Network&)> edit) {
  {
    std::lock_guard lock(mutex_);
    pendingEdits_.push_back(std::move(edit));
  }
  wake_.notify_all();
}

std::optional<SolverSnapshot> LiveSolver::latestSnapshot() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

std::shared_ptr<const std::vector<Eigen::Vector3d>> LiveSolver::displayPointsFor(int curve, const core::EmbeddedCurve& now,
                                                                                 const core::LimitSurface* surface,
                                                                                 double rodRadius) const {
  std::lock_guard lock(mutex_);
  if (!latest_ || latest_->surface != surface || curve < 0 || curve >= static_cast<int>(latest_->displayPoints.size()) ||
      latest_->network.parameters().rodRadius != rodRadius || !latest_->displayPoints[curve] ||
      latest_->network.curve(curve).points != now.points)
    return nullptr;
  return latest_->displayPoints[curve];
}

void LiveSolver::addDisplayPoints(const WorkerState& state, const SolverSnapshot* previous, SolverSnapshot& s) {
  const core::Network& net = s.network;
  const double radius = net.parameters().rodRadius;
  const bool reuse = previous && previous->surface == s.surface && previous->network.curveCount() == net.curveCount() &&
                     previous->network.parameters().rodRadius == radius;
  s.displayPoints.resize(net.curveCount());
  for (int c = 0; c < net.curveCount(); ++c) {
    if (reuse && previous->displayPoints[c] && previous->network.curve(c).points == net.curve(c).points) {
      s.displayPoints[c] = previous->displayPoints[c];
      continue;
    }
    s.displayPoints[c] = std::make_shared<const std::vector<Eigen::Vector3d>>(
        core::liftedCurvePositions(*state.embedding, net.curve(c), 0.5 * radius));
  }
}

void LiveSolver::publish(SolverSnapshot snapshot) {
  bool notify = false;
  {
    std::lock_guard lock(mutex_);
    latest_ = std::move(snapshot);
    notify = !notificationPending_;
    notificationPending_ = true;
  }
  if (notify) QMetaObject::invokeMethod(this, &LiveSolver::notifyStepped, Qt::QueuedConnection);
}

void LiveSolver::notifyStepped() {
  const auto since = std::chrono::steady_clock::now() - lastNotified_;
  if (since < kSnapshotInterval) {
    // Later snapshots replace the latest meanwhile; this one notification stands for them all.
    const auto wait = std::chrono::ceil<std::chrono::milliseconds>(kSnapshotInterval - since);
    QTimer::singleShot(wait, this, &LiveSolver::notifyStepped);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    notificationPending_ = false;
  }
  lastNotified_ = std::chrono::steady_clock::now();
  emit stepped();
}

void LiveSolver::holdSteps(bool hold) {
  {
    std::lock_guard lock(mutex_);
    if (hold == held_) return;
    held_ = hold;
    if (hold) heldSince_ = std::chrono::steady_clock::now();
  }
  if (!hold) wake_.notify_all();
}

bool LiveSolver::holding() const {
  std::lock_guard lock(mutex_);
  return held_;
}

std::chrono::nanoseconds LiveSolver::heldTime() const {
  std::lock_guard lock(mutex_);
  return heldTime_;
}

void LiveSolver::waitOutHold() {
  std::unique_lock lock(mutex_);
  if (!held_) return;
  const auto start = std::chrono::steady_clock::now();
  // Measured from when the hold began: a hold set long ago (a lost release) is already over.
  wake_.wait_until(lock, heldSince_ + kFrameHoldLimit, [&] { return !held_ || stopRequested_; });
  heldTime_ += std::chrono::steady_clock::now() - start;
}

void LiveSolver::run(WorkerState state) {
  QString why;
  try {
    runSteps(state);
  } catch (const std::bad_alloc&) {
    why = tr("the solver ran out of memory");
  } catch (const std::exception& e) {
    why = QString::fromUtf8(e.what());
  } catch (...) {
    why = tr("the solver failed");
  }
  running_ = false;
  if (!why.isEmpty()) QMetaObject::invokeMethod(this, [this, why] { emit failed(why); }, Qt::QueuedConnection);
}

void LiveSolver::runSteps(WorkerState& state) {
  using Clock = std::chrono::steady_clock;
  const core::LimitSurfaceEmbedding& embedding = *state.embedding;
  const std::vector<int>& active = state.active;
  const core::SolverSettings& settings = state.settings;
  std::unique_ptr<core::NetworkSolver>& solver = state.solver;
  int iteration = 0;
  std::deque<Clock::time_point> recent;  // end times of the last steps, for a live rate
  std::deque<double> energies;           // energies of the last steps, to see it has settled
  bool converged = false;
  std::optional<SolverSnapshot> published;  // the last one, whose display points the next reuses
  for (;;) {
    std::optional<std::vector<core::Pull>> pulls;
    std::deque<std::function<void(core::Network&)>> edits;
    {
      std::unique_lock lock(mutex_);
      // Converged and nothing new to do: sleep until an edit or stop arrives.
      wake_.wait(lock, [&] { return stopRequested_ || !converged || pendingPulls_ || !pendingEdits_.empty(); });
      if (stopRequested_) break;
      pulls.swap(pendingPulls_);
      edits.swap(pendingEdits_);
    }
    if (!edits.empty()) {
      core::Network edited = solver->network();
      try {
        for (auto& e : edits) e(edited);
        solver = std::make_unique<core::NetworkSolver>(embedding, edited, active, settings);
      } catch (const core::InputError& e) {
        const QString why = QString::fromUtf8(e.what());
        QMetaObject::invokeMethod(this, [this, why] { emit editFailed(why); }, Qt::QueuedConnection);
      }
    }
    if (pulls) {
      try {
        solver->setPulls(*pulls);
      } catch (const core::InputError& e) {
        const QString why = QString::fromUtf8(e.what());
        QMetaObject::invokeMethod(this, [this, why] { emit editFailed(why); }, Qt::QueuedConnection);
      }
    }
    if (pulls || !edits.empty()) energies.clear();  // a changed problem: watch it anew
    waitOutHold();
    core::StepReport report = solver->step();
    converged = report.status == core::StepReport::Status::Converged;
    // The gradient test alone may never pass in floating point (barrier and surface noise
    // near 1e-5): treat a solve whose energy has stopped falling as settled too, so an idle
    // design costs no CPU.
    energies.push_back(report.energy);
    if (energies.size() > kSettleWindow) energies.pop_front();
    if (!converged && energies.size() == kSettleWindow &&
        energies.front() - energies.back() <= kSettleTolerance * (1.0 + std::abs(energies.back())))
      converged = true;
    if (report.status == core::StepReport::Status::Rejected) {
      // A rejected step leaves the state unchanged; with no edit pending it would repeat
      // forever, so wait for one as when converged.
      converged = true;
      const QString why = QString::fromStdString(report.reason);
      QMetaObject::invokeMethod(this, [this, why] { emit stalled(why); }, Qt::QueuedConnection);
    } else {
      ++iteration;
      recent.push_back(Clock::now());
      if (recent.size() > 20) recent.pop_front();
      if (state.afterStep && !state.afterStep(*solver, report, iteration)) converged = true;
    }
    SolverSnapshot s;
    s.network = solver->network();
    s.iteration = iteration;
    s.energy = solver->energy().total();
    s.last = report;
    s.converged = converged;
    s.threads = solver->threads();
    if (recent.size() > 1) {
      const double span = std::chrono::duration<double>(recent.back() - recent.front()).count();
      s.iterationsPerSecond = span > 0 ? (recent.size() - 1) / span : 0.0;
    }
    s.surface = state.surface.get();
    addDisplayPoints(state, published ? &*published : nullptr, s);
    published = s;
    publish(std::move(s));
  }
}

}  // namespace cw::commands
