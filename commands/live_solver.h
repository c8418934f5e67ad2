#pragma once
#include "core/solver/embedding_surface.h"
#include "core/solver/network.h"
#include "core/solver/newton_solver.h"
#include "core/util/input_error.h"

#include <QObject>
#include <QString>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace cw::core { class LimitSurface; }

namespace cw::commands {

/** One look at a running solve: the latest network and how the solve is going. */
struct SolverSnapshot {
  core::Network network{0};
  int iteration = 0;             ///< steps taken since start()
  double energy = 0.0;
  double iterationsPerSecond = 0.0;
  core::StepReport last;
  bool converged = false;
  int threads = 0;  ///< the solver's threads (one core is left to the GUI when settings leave it open)
  /** Per curve, its points as the view draws them (liftedCurvePositions by half the rod
   *  radius), evaluated on the worker so that the GUI thread need not evaluate the surface for
   *  the curves a step moved; shared with earlier snapshots for curves that did not move. */
  std::vector<std::shared_ptr<const std::vector<Eigen::Vector3d>>> displayPoints;
  const core::LimitSurface* surface = nullptr;  ///< the surface displayPoints were evaluated on
};

/** Runs the network solver in a worker thread, step by step, while the GUI stays responsive.
 *  The worker owns a copy of the network; the GUI reads snapshots (latestSnapshot(), signalled
 *  by `stepped`, at most one pending notification so a slow GUI is never flooded) and hands
 *  edits over through a small thread-safe queue: pulls while dragging, or any change to the
 *  network, applied between two steps. When converged (gradient below tolerance, or the energy
 *  no longer falling over the last steps) the worker sleeps until an edit arrives.
 *  stop() returns only after the worker has finished its current step, so the network it last
 *  published is consistent. */
class LiveSolver : public QObject {
  Q_OBJECT
public:
  explicit LiveSolver(QObject* parent = nullptr);
  ~LiveSolver() override;

  /** Called on the worker after every step that was not rejected, with the solver (which it
   *  may change between steps, e.g. its target scales) and the number of steps taken; false
   *  means done: the worker then sleeps as when converged. */
  using StepHook = std::function<bool(core::NetworkSolver&, const core::StepReport&, int iteration)>;

  /** Stops any running solve and starts a new one on `network` (the active curves move). The
   *  surface must be the one the network lives on; the worker keeps it alive. Throws
   *  core::InputError (from the solver) when the start state is invalid; nothing then runs. */
  void start(std::shared_ptr<const core::LimitSurface> surface, const core::Network& network,
             const std::vector<int>& activeCurves, const core::SolverSettings& settings = {},
             StepHook afterStep = {});
  /** Waits for the current step, then ends the worker. Safe to call when idle. */
  void stop();
  bool isRunning() const { return running_.load(); }

  /** Replaces the pulls (dragging). Thread-safe; taken up before the next step. */
  void setPulls(std::vector<core::Pull> pulls);
  /** Queues a change of the network (new target scale, connection, ...) for the worker; the
   *  solver restarts from the edited network between two steps. A failing edit is reported
   *  through `editFailed` and leaves the worker's network as it was. */
  void postEdit(std::function<void(core::Network&)> edit);

  /** Holds the worker before its next step while a frame is drawn (true) and lets it go on
   *  (false). With a software renderer the frame's rasteriser threads need the cores the
   *  solver steps on; a hold never lasts longer than kFrameHoldLimit, so a frame whose end is
   *  never reported costs steps, not the solve. Thread-safe. */
  void holdSteps(bool hold);
  bool holding() const;
  /** How long the worker has waited in holds since start() (for the benchmarks and tests). */
  std::chrono::nanoseconds heldTime() const;
  /** The longest a hold keeps the worker: a software frame takes 15 to 30 ms of the
   *  rasterisers' time (the 40-circle bunny on two cores), so a frame that never reports its
   *  end costs at most this much solver time. */
  static constexpr std::chrono::milliseconds kFrameHoldLimit{40};

  /** The newest published state, if any step or the start has published one. */
  std::optional<SolverSnapshot> latestSnapshot() const;
  /** The latest snapshot's display points of `curve` when they belong to exactly these surface
   *  points on this surface at this rod radius, else null: the GUI's cheap way to draw what the
   *  worker already evaluated. */
  std::shared_ptr<const std::vector<Eigen::Vector3d>> displayPointsFor(int curve, const core::EmbeddedCurve& now,
                                                                       const core::LimitSurface* surface,
                                                                       double rodRadius) const;

signals:
  /** A newer snapshot is available (queued to the receiver's thread). */
  void stepped();
  void editFailed(const QString& reason);
  /** The worker stopped by itself (a rejected step it cannot get past). */
  void stalled(const QString& reason);
  /** The worker failed (an exception in the solver) and stopped; the last snapshot stands. */
  void failed(const QString& reason);

private:
  /** The worker's body: runSteps, with any exception reported as failed() instead of ending
   *  the program. */
  /** What start() built and the worker then owns: the solver, and what it refers to. */
  struct WorkerState {
    std::shared_ptr<const core::LimitSurface> surface;
    std::unique_ptr<core::LimitSurfaceEmbedding> embedding;
    std::unique_ptr<core::NetworkSolver> solver;
    std::vector<int> active;
    core::SolverSettings settings;
    StepHook afterStep;
  };
  void run(WorkerState state);
  void runSteps(WorkerState& state);
  void publish(SolverSnapshot snapshot);
  /** Fills the snapshot's display points, evaluating only the curves whose points differ from
   *  those of `previous` (the last snapshot published). */
  static void addDisplayPoints(const WorkerState& state, const SolverSnapshot* previous, SolverSnapshot& s);
  /** On the GUI thread: emits stepped, or waits until kSnapshotInterval has passed since the
   *  last time it did. */
  void notifyStepped();
  /** On the worker, before a step: waits while a hold is on, at most kFrameHoldLimit. */
  void waitOutHold();

  std::thread worker_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stopRequested_{false};

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable wake_;
  std::optional<std::vector<core::Pull>> pendingPulls_;
  std::deque<std::function<void(core::Network&)>> pendingEdits_;
  std::optional<SolverSnapshot> latest_;
  bool notificationPending_ = false;
  bool held_ = false;
  std::chrono::steady_clock::time_point heldSince_;
  std::chrono::nanoseconds heldTime_{0};
  std::chrono::steady_clock::time_point lastNotified_;  ///< GUI thread only
};

}  // namespace cw::commands
