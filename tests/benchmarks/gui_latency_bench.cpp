// How the workstation feels while the live solver runs: opens a project (the bundled bunny
// network, or argv[1]) in the main window, drags a curve with the Select tool for a few seconds
// (a pointer move every 16 ms, as a hand makes them, back and forth over the surface) and prints JSON: the event loop's lateness
// (a 5 ms timer's ticks against when they were due: median and maximum, ms) and the solver
// snapshots received and drawn per second (a snapshot is drawn when a frame follows it). A
// benchmark, not a test: run it under a display
// (`xvfb-run -a ./build/tests/benchmarks/bench_gui_latency`).
#include "app/gui/main_window.h"
#include "commands/document.h"
#include "commands/live_solver.h"
#include "core/surface/limit_surface.h"
#include "plugins/manual/manual_mode.h"
#include "views/surface_view.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QMouseEvent>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <optional>
#include <vector>

namespace {

constexpr int kProbeMs = 5;          // the lateness probe's period
constexpr int kMoveMs = 16;          // one pointer move per frame of a 60 Hz mouse
constexpr int kDragMs = 4000;        // how long the hand drags
constexpr int kDragPixelsPerMove = 1;
/** The hand moves back and forth this far from where it grabbed: a straight drag of 4 s left
 *  the bunny's silhouette after about a second, and a pointer off the surface pulls nothing, so
 *  the solver settled and the rest of the run measured an idle window. */
constexpr int kDragReachPixels = 24;
constexpr int kFrames = 15;          // repaints timed before the drag

QPoint onCurve(cw::app::MainWindow& w, int curve, int vertex) {
  const auto& doc = w.document();
  const auto e = doc.surface()->evaluate(doc.network().curve(curve).points[vertex]);
  return w.view().project(e.x + 0.5 * doc.network().parameters().rodRadius * e.normal);
}

/** A screen point on a curve the view shows (the pointer picks it), or nullopt. */
std::optional<QPoint> visibleCurvePoint(cw::app::MainWindow& w) {
  const auto& net = w.document().network();
  for (int c = 0; c < net.curveCount(); ++c)
    for (int v = 0; v < static_cast<int>(net.curve(c).points.size()); v += 4) {
      const QPoint p = onCurve(w, c, v);
      if (w.view().rect().adjusted(50, 50, -50, -200).contains(p) && w.view().pickCurve(p, nullptr) == c) return p;
    }
  return std::nullopt;
}

void moveTo(QWidget* view, const QPoint& p) {
  QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(view, &move);
}

}  // namespace

int main(int argc, char** argv) {
  cw::views::SurfaceView::useVtkSurfaceFormat();
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  // Arguments: [--full-detail] [--no-frame-hold] [--window WxH] [project.cwk]; --full-detail
  // keeps the full surface while the network moves (no coarse stand-in for slow frames), for
  // comparison; --no-frame-hold lets the solver step while frames are drawn; --window sets the
  // main window's size (default 1600x1000).
  QStringList args = app.arguments().mid(1);
  const bool fullDetail = args.removeAll("--full-detail") > 0;
  const bool frameHold = args.removeAll("--no-frame-hold") == 0;
  QSize windowSize(1600, 1000);
  if (const int at = args.indexOf("--window"); at >= 0 && at + 1 < args.size()) {
    const QStringList wh = args[at + 1].split('x');
    if (wh.size() == 2) windowSize = QSize(wh[0].toInt(), wh[1].toInt());
    args.remove(at, 2);
  }
  const QString path = !args.isEmpty() ? args.front() : QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/bunny-network.cwk");
  QTemporaryDir recovery;
  cw::app::MainWindow w(recovery.path());
  w.resize(windowSize);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return 1;
  QString error;
  if (!w.openPath(path, &error) || w.document().network().curveCount() == 0) {
    std::fprintf(stderr, "bench_gui_latency: %s\n", error.isEmpty() ? "the project has no curves" : qPrintable(error));
    return 1;
  }
  if (fullDetail) w.view().setInteractiveFrameBudget(1e9);
  if (!frameHold)  // connected after the window's own hold, so each frame's hold is lifted at once
    QObject::connect(&w.view(), &cw::views::SurfaceView::frameSubmitted, &w, [&w] { w.solver().holdSteps(false); });
  w.activateMode("manual");
  auto* mode = dynamic_cast<cw::plugins::ManualMode*>(w.modes().active());
  if (!mode) return 1;
  mode->setTool(cw::plugins::ManualMode::Tool::Select);
  QTest::qWait(200);

  // One frame of the whole scene on its own (the renderer's share of the lateness below), as
  // the view times its own frames: the median of a few.
  std::vector<double> frames;
  for (int k = 0; k < kFrames; ++k) {
    w.view().requestFrame();
    QTest::qWait(kMoveMs);
    frames.push_back(w.view().lastFullFrameMs());
  }
  std::sort(frames.begin(), frames.end());

  // A snapshot counts as drawn when a frame follows it; several between two frames count once.
  int received = 0, drawn = 0;
  bool fresh = false;
  QObject::connect(&w.document(), &cw::commands::Document::networkChanged, [&] { ++received, fresh = true; });
  QObject::connect(&w.view(), &cw::views::SurfaceView::frameDrawn, [&] {
    if (fresh) ++drawn;
    fresh = false;
  });
  std::vector<double> lateness;
  QElapsedTimer clock;
  clock.start();
  qint64 due = kProbeMs;
  QTimer probe;
  probe.setTimerType(Qt::PreciseTimer);
  QObject::connect(&probe, &QTimer::timeout, [&] {
    const qint64 now = clock.elapsed();
    lateness.push_back(static_cast<double>(std::max<qint64>(0, now - due)));
    due = now + kProbeMs;
  });
  QWidget* view = &w.view();
  const std::optional<QPoint> picked = visibleCurvePoint(w);
  if (!picked) {
    std::fprintf(stderr, "bench_gui_latency: no curve is in view to drag\n");
    return 1;
  }
  const QPoint grab = *picked;
  QTest::mousePress(view, Qt::LeftButton, {}, grab);
  QPoint at = grab;
  int direction = 1;
  // A mouse reports at its own pace whatever the window is doing: a precise timer keeps to its
  // schedule, where a coarse one re-arms from each late tick and slows the hand down with the
  // window it measures (about 28 moves a second instead of 60 while frames take 25 ms).
  QTimer hand;
  hand.setTimerType(Qt::PreciseTimer);
  QObject::connect(&hand, &QTimer::timeout, [&] {
    if (std::abs(at.y() + direction * kDragPixelsPerMove - grab.y()) > kDragReachPixels) direction = -direction;
    at += QPoint(0, direction * kDragPixelsPerMove);
    moveTo(view, at);
  });
  drawn = received = 0;
  const auto heldBefore = w.solver().heldTime();
  const int iterationBefore = w.solver().latestSnapshot() ? w.solver().latestSnapshot()->iteration : 0;
  probe.start(kProbeMs);
  hand.start(kMoveMs);
  QTest::qWait(kDragMs);
  hand.stop();
  probe.stop();
  const double held = std::chrono::duration<double>(w.solver().heldTime() - heldBefore).count();
  const int steps = (w.solver().latestSnapshot() ? w.solver().latestSnapshot()->iteration : 0) - iterationBefore;
  QTest::mouseRelease(view, Qt::LeftButton, {}, at);
  w.settleMode();

  if (!mode->selected()) {
    std::fprintf(stderr, "bench_gui_latency: the press did not pick the curve\n");
    return 1;
  }
  std::sort(lateness.begin(), lateness.end());
  const double median = lateness.empty() ? 0.0 : lateness[lateness.size() / 2];
  const double worst = lateness.empty() ? 0.0 : lateness.back();
  std::printf("{\n \"project\": \"%s\",\n \"full_detail\": %s,\n \"curves\": %d,\n \"drag_seconds\": %.1f,\n"
              " \"event_loop_lateness_median_ms\": %.1f,\n \"event_loop_lateness_max_ms\": %.1f,\n"
              " \"snapshots_received_per_second\": %.1f,\n \"snapshots_drawn_per_second\": %.1f,\n"
              " \"full_frame_ms_median\": %.1f,\n \"frame_hold\": %s,\n \"solver_held_fraction\": %.2f,\n"
              " \"solver_steps_per_second\": %.0f\n}\n",
              qPrintable(QFileInfo(path).fileName()), fullDetail ? "true" : "false", w.document().network().curveCount(), kDragMs / 1000.0, median,
              worst, received / (kDragMs / 1000.0), drawn / (kDragMs / 1000.0), frames[frames.size() / 2],
              frameHold ? "true" : "false", held / (kDragMs / 1000.0), steps / (kDragMs / 1000.0));
  return 0;
}
