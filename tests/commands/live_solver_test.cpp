#include "commands/live_solver.h"
#include "core/mesh/sample_meshes.h"
#include "core/solver/curve_placement.h"
#include "core/solver/embedding_surface.h"
#include "core/surface/limit_surface.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QThread>
#include <cmath>
#include <gtest/gtest.h>

#include <cstdlib>
#include <thread>
#include <random>

using namespace cw;

namespace {

/** Distance between segments pq and rs, by a dense independent search (not the solver's). */
double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r,
                       const Eigen::Vector3d& s) {
  double best = std::numeric_limits<double>::infinity();
  constexpr int n = 24;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector3d a = p + (q - p) * (double(i) / n);
    // Closest point of rs to a, exactly.
    const Eigen::Vector3d d = s - r;
    const double t = std::clamp((a - r).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a - (r + t * d)).norm());
  }
  return best;
}

struct Scene {
  std::shared_ptr<core::LimitSurface> surface =
      std::make_shared<core::LimitSurface>(core::makeIcosphere(2));
  core::Network network{surface->faceCount()};

  Scene() {
    core::LimitSurfaceEmbedding embedding(*surface);
    const auto circle = core::regularPolygon(39);
    const core::SurfacePoint centres[] = {{0, 0.3, 0.3}, {40, 0.3, 0.3}, {90, 0.3, 0.3}};
    for (const auto& c : centres) {
      core::EmbeddedCurve curve = core::makeEmbeddedCurve(embedding, c, Eigen::Vector3d(1, 0.3, 0.2), circle, true, 0.05);
      curve.targetScale = 0.12;  // grow, so the solver has work for many steps
      network.addCurve(std::move(curve));
    }
  }
  std::vector<int> all() const { return {0, 1, 2}; }

  /** Every point valid and finite, scales finite, and no two curves closer than d_min. */
  ::testing::AssertionResult consistent(const core::Network& n) const {
    std::vector<std::vector<Eigen::Vector3d>> pos(n.curveCount());
    for (int c = 0; c < n.curveCount(); ++c) {
      const auto& curve = n.curve(c);
      if (!std::isfinite(curve.scale)) return ::testing::AssertionFailure() << "curve " << c << " scale not finite";
      for (const auto& p : curve.points) {
        if (!std::isfinite(p.u) || !std::isfinite(p.v) || p.face < 0 || p.face >= surface->faceCount())
          return ::testing::AssertionFailure() << "curve " << c << " has an invalid point";
        pos[c].push_back(surface->position(p));
      }
    }
    const double dMin = n.parameters().dMin();
    for (int a = 0; a < n.curveCount(); ++a)
      for (int b = a + 1; b < n.curveCount(); ++b)
        for (std::size_t i = 0; i < pos[a].size(); ++i)
          for (std::size_t j = 0; j < pos[b].size(); ++j) {
            const double d = segmentDistance(pos[a][i], pos[a][(i + 1) % pos[a].size()], pos[b][j],
                                             pos[b][(j + 1) % pos[b].size()]);
            if (d < dMin) return ::testing::AssertionFailure() << "curves " << a << ", " << b << " at " << d;
          }
    return ::testing::AssertionSuccess();
  }
};

}  // namespace

TEST(LiveSolver, PublishesStepsAndStopsMidRunWithAConsistentNetwork) {
  Scene scene;
  commands::LiveSolver solver;
  QSignalSpy stepped(&solver, &commands::LiveSolver::stepped);
  solver.start(scene.surface, scene.network, scene.all());
  ASSERT_TRUE(solver.isRunning());
  ASSERT_TRUE(stepped.wait(10000));
  QElapsedTimer t;
  t.start();
  while (solver.latestSnapshot()->iteration < 3 && t.elapsed() < 20000) QCoreApplication::processEvents();
  solver.stop();
  EXPECT_FALSE(solver.isRunning());
  const auto snap = solver.latestSnapshot();
  ASSERT_TRUE(snap.has_value());
  EXPECT_GE(snap->iteration, 3);
  EXPECT_TRUE(std::isfinite(snap->energy));
  EXPECT_TRUE(scene.consistent(snap->network));
  // The curves grew toward their target: the solve really ran in the worker.
  EXPECT_GT(snap->network.curve(0).scale, scene.network.curve(0).scale);
  // After stop nothing more arrives.
  const int before = snap->iteration;
  QCoreApplication::processEvents();
  EXPECT_EQ(solver.latestSnapshot()->iteration, before);
}

TEST(LiveSolver, TwoHundredRapidEditsWhileSolvingKeepTheNetworkConsistent) {
  Scene scene;
  commands::LiveSolver solver;
  solver.start(scene.surface, scene.network, scene.all());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> scale(0.06, 0.14), wiggle(-0.05, 0.05);
  QSignalSpy failures(&solver, &commands::LiveSolver::editFailed);
  for (int i = 0; i < 200; ++i) {
    if (i % 2 == 0) {
      const double s = scale(rng);
      const int c = i % 3;
      solver.postEdit([c, s](core::Network& n) { n.setTargetScale(c, s); });
    } else {
      // A drag: pull curve 0's first point toward a point near where it is.
      const auto snap = solver.latestSnapshot();
      const Eigen::Vector3d at = scene.surface->position(snap->network.curve(0).points[0]);
      solver.setPulls({core::Pull{0, 0.0, at + Eigen::Vector3d(wiggle(rng), wiggle(rng), wiggle(rng))}});
    }
    if (i % 10 == 0) QCoreApplication::processEvents();
  }
  // An edit that must fail is reported and changes nothing.
  solver.postEdit([](core::Network& n) { n.setTargetScale(7, 1.0); });
  QElapsedTimer t;
  t.start();
  while (failures.isEmpty() && t.elapsed() < 20000) QCoreApplication::processEvents();
  solver.stop();
  EXPECT_EQ(failures.size(), 1);
  const auto snap = solver.latestSnapshot();
  ASSERT_TRUE(snap.has_value());
  EXPECT_TRUE(scene.consistent(snap->network));
  EXPECT_EQ(snap->network.curveCount(), 3);
}

TEST(LiveSolver, AFailureInTheWorkerIsReportedNotFatal) {
  // Anything the solver throws in its thread (not only bad input) ends the solve and is
  // reported; the program and the last published state stand.
  Scene scene;
  commands::LiveSolver solver;
  QSignalSpy stepped(&solver, &commands::LiveSolver::stepped), failed(&solver, &commands::LiveSolver::failed);
  solver.start(scene.surface, scene.network, scene.all());
  ASSERT_TRUE(stepped.wait(10000));
  solver.postEdit([](core::Network&) { throw std::runtime_error("the disk caught fire"); });
  ASSERT_TRUE(failed.wait(10000));
  EXPECT_EQ(failed.first().first().toString(), QString("the disk caught fire"));
  EXPECT_FALSE(solver.isRunning());
  const auto snap = solver.latestSnapshot();
  ASSERT_TRUE(snap.has_value());
  EXPECT_TRUE(scene.consistent(snap->network));
  solver.stop();
  solver.start(scene.surface, scene.network, scene.all());  // and it starts again
  EXPECT_TRUE(solver.isRunning());
  solver.stop();
}

TEST(LiveSolver, AHoldNobodyLiftsEndsAtItsLimitAndTheSolveGoesOn) {
  // A frame holds the worker before its next step; were the frame's end never reported, the
  // solve would still go on after kFrameHoldLimit.
  Scene scene;
  commands::LiveSolver solver;
  using Clock = std::chrono::steady_clock;
  std::vector<Clock::time_point> stepEnds;  // written by the worker only, read after stop()
  constexpr int kHeldAfter = 3, kLast = 6;
  solver.start(scene.surface, scene.network, scene.all(), {},
               [&](core::NetworkSolver&, const core::StepReport&, int iteration) {
                 stepEnds.push_back(Clock::now());
                 if (iteration == kHeldAfter) solver.holdSteps(true);
                 return iteration < kLast;
               });
  QElapsedTimer t;
  t.start();
  while ((!solver.latestSnapshot() || !solver.latestSnapshot()->converged) && t.elapsed() < 20000)
    QCoreApplication::processEvents();
  EXPECT_TRUE(solver.holding());  // nobody lifted it
  solver.stop();
  ASSERT_EQ(static_cast<int>(stepEnds.size()), kLast);
  const auto held = stepEnds[kHeldAfter] - stepEnds[kHeldAfter - 1];
  EXPECT_GE(held, commands::LiveSolver::kFrameHoldLimit);
  EXPECT_GE(solver.heldTime(), commands::LiveSolver::kFrameHoldLimit / 2);
  // Only that step waited: the hold, begun long ago, is over for the later ones.
  for (int i = kHeldAfter + 1; i < kLast; ++i)
    EXPECT_LT(stepEnds[i] - stepEnds[i - 1], held) << "step " << i + 1;
  const auto snap = solver.latestSnapshot();
  ASSERT_TRUE(snap.has_value());
  EXPECT_EQ(snap->iteration, kLast);
  EXPECT_TRUE(scene.consistent(snap->network));
}

TEST(LiveSolver, ABadStartThrowsAndRunsNothing) {
  Scene scene;
  commands::LiveSolver solver;
  EXPECT_THROW(solver.start(scene.surface, scene.network, {5}), core::InputError);
  EXPECT_FALSE(solver.isRunning());
  solver.stop();  // harmless when idle
}

TEST(LiveSolver, ASettledSolveSleepsUntilTheNextEdit) {
  Scene scene;
  for (int c = 0; c < 3; ++c) scene.network.setTargetScale(c, std::nullopt);  // nothing to grow
  commands::LiveSolver solver;
  solver.start(scene.surface, scene.network, scene.all());
  QElapsedTimer t;
  t.start();
  while (!(solver.latestSnapshot()->converged) && t.elapsed() < 20000) QCoreApplication::processEvents();
  ASSERT_TRUE(solver.latestSnapshot()->converged);
  const int settledAt = solver.latestSnapshot()->iteration;
  QThread::msleep(200);
  QCoreApplication::processEvents();
  EXPECT_EQ(solver.latestSnapshot()->iteration, settledAt);  // asleep: no steps without an edit
  solver.postEdit([](core::Network& n) { n.setTargetScale(0, 0.08); });
  t.restart();
  while (solver.latestSnapshot()->iteration == settledAt && t.elapsed() < 20000) QCoreApplication::processEvents();
  EXPECT_GT(solver.latestSnapshot()->iteration, settledAt);  // woken by the edit
  solver.stop();
}

TEST(LiveSolver, LeavesACoreToTheGuiUnlessTheSettingsSayOtherwise) {
  // From the first step on, before any edit rebuilds the solver.
  Scene scene;
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  for (int asked : {0, 3}) {
    SCOPED_TRACE(asked);
    commands::LiveSolver solver;
    QSignalSpy stepped(&solver, &commands::LiveSolver::stepped);
    core::SolverSettings settings;
    settings.threads = asked;
    solver.start(scene.surface, scene.network, scene.all(), settings);
    ASSERT_TRUE(stepped.wait(10000));
    solver.stop();
    const int expected = asked > 0 ? asked : std::max(1, cores - 1);
    if (asked == 0 && std::getenv("CURVEWORK_SOLVER_THREADS")) continue;  // a measurement's override
    EXPECT_EQ(solver.latestSnapshot()->threads, expected);
  }
}


TEST(LiveSolver, NotifiesAtMostOncePerFrameAndTheLastSnapshotStillArrives) {
  // Three small circles step far faster than a display draws: the notifications are paced to
  // one per frame (16 ms), each standing for every snapshot since the one before.
  Scene scene;
  commands::LiveSolver solver;
  int notifications = 0, lastSeen = -1;
  QObject::connect(&solver, &commands::LiveSolver::stepped, [&] {
    ++notifications;
    lastSeen = solver.latestSnapshot()->iteration;
  });
  solver.start(scene.surface, scene.network, scene.all());
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < 1000) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
  const qint64 elapsed = t.elapsed();
  const int steps = solver.latestSnapshot()->iteration;
  ASSERT_GT(steps, 0);
  EXPECT_LE(notifications, elapsed / 16 + 2) << steps << " steps";
  EXPECT_GT(notifications, 0);
  // However many steps were coalesced, a notification follows the latest snapshot.
  solver.stop();
  QElapsedTimer drain;
  drain.start();
  while (drain.elapsed() < 100) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
  EXPECT_EQ(lastSeen, solver.latestSnapshot()->iteration);
}
