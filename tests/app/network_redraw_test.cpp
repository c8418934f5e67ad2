// The 3D view follows network changes by evaluating only what moved: a solver step or drag
// redraws the curves it moved, a highlight none, any other edit all of them; and what is drawn
// is always what evaluating every curve would draw.
#include "app/gui/main_window.h"
#include "app/gui/network_wiring.h"
#include "app/gui/surface_display.h"
#include "commands/document.h"
#include "commands/live_solver.h"
#include "core/surface/limit_surface.h"
#include "views/network_display.h"
#include "views/surface_view.h"

#include "tests/app/gui_test_support.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

namespace {

/** The display of the document's network with every curve evaluated anew. */
cw::views::NetworkDisplay evaluatedAnew(const cw::commands::Document& doc, const cw::views::NetworkHighlight& h = {}) {
  return cw::views::makeNetworkDisplay(doc.network(), *doc.surface(), h, doc.network().parameters().rodRadius);
}

bool sameDisplay(const cw::views::NetworkDisplay& a, const cw::views::NetworkDisplay& b) {
  if (a.curves.size() != b.curves.size() || a.connections != b.connections || a.pins != b.pins) return false;
  for (std::size_t c = 0; c < a.curves.size(); ++c)
    if (a.curves[c].points != b.curves[c].points || a.curves[c].state != b.curves[c].state) return false;
  return a.radius == b.radius;
}

/** As sameDisplay, the points within `tolerance` (evaluated by another path: the solver's). */
bool closeDisplay(const cw::views::NetworkDisplay& a, const cw::views::NetworkDisplay& b, double tolerance) {
  if (a.curves.size() != b.curves.size() || a.radius != b.radius) return false;
  for (std::size_t c = 0; c < a.curves.size(); ++c) {
    if (a.curves[c].points.size() != b.curves[c].points.size() || a.curves[c].state != b.curves[c].state) return false;
    for (std::size_t i = 0; i < a.curves[c].points.size(); ++i)
      if ((a.curves[c].points[i] - b.curves[c].points[i]).norm() > tolerance) return false;
  }
  return true;
}

/** The first curve without pins (its points may all move). */
int unpinnedCurve(const cw::core::Network& n) {
  for (int c = 0; c < n.curveCount(); ++c) {
    bool pinned = false;
    for (const auto& p : n.pins()) pinned = pinned || p.curve == c;
    if (!pinned) return c;
  }
  return -1;
}

/** The network with curve c's vertices each moved toward the middle of its face, as a step. */
cw::core::Network withCurveMoved(const cw::core::Network& n, int c) {
  cw::core::Network moved = n;
  std::vector<cw::core::SurfacePoint> points = moved.curve(c).points;
  for (auto& p : points) {
    p.u = 0.9 * p.u + 0.1 / 3.0;
    p.v = 0.9 * p.v + 0.1 / 3.0;
  }
  moved.setCurveState(c, points, moved.curve(c).scale);
  return moved;
}

/** Shows the window and opens the bundled bunny network in it; false (and `error`) otherwise. */
bool showBunnyNetwork(cw::app::MainWindow& w, QString* error) {
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  return w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/bunny-network.cwk"), error);
}

}  // namespace

class NetworkRedrawTest : public QObject {
  Q_OBJECT
  QTemporaryDir recovery_;

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("CurveworkTest");
  }

  void redrawsOnlyWhatChanged() {
    cw::app::MainWindow w(recovery_.path());
    QString error;
    QVERIFY2(showBunnyNetwork(w, &error), qPrintable(error));
    cw::commands::Document& doc = w.document();
    const int curves = doc.network().curveCount();
    QVERIFY(curves >= 3);
    QCOMPARE(w.networkWiring().curvesEvaluatedByLastDraw(), curves);
    QVERIFY(sameDisplay(w.view().network(), evaluatedAnew(doc)));

    // A step that moves one curve's vertices (each toward the middle of its face).
    const int c = unpinnedCurve(doc.network());
    QVERIFY(c >= 0);
    doc.setNetworkLive(withCurveMoved(doc.network(), c));
    QCOMPARE(w.networkWiring().curvesEvaluatedByLastDraw(), 1);
    QVERIFY(sameDisplay(w.view().network(), evaluatedAnew(doc)));
    QCOMPARE(w.view().lastNetworkUpdate().moved, 1);
    QCOMPARE(w.view().lastNetworkUpdate().rebuilt, 0);

    // A highlight evaluates nothing.
    cw::plugins::NetworkHighlight h;
    h.selected = c;
    w.networkWiring().setHighlight(h);
    QCOMPARE(w.networkWiring().curvesEvaluatedByLastDraw(), 0);
    cw::views::NetworkHighlight viewHighlight;
    viewHighlight.selected = c;
    QVERIFY(sameDisplay(w.view().network(), evaluatedAnew(doc, viewHighlight)));
    w.networkWiring().setHighlight({});

    // Anything else (here a lock) evaluates every curve.
    cw::core::Network locked = doc.network();
    locked.setLocked((c + 1) % curves, true);
    doc.setNetworkLive(locked);
    QCOMPARE(w.networkWiring().curvesEvaluatedByLastDraw(), curves);
    QVERIFY(sameDisplay(w.view().network(), evaluatedAnew(doc)));
    QCOMPARE(w.view().network().curves[(c + 1) % curves].state, cw::views::CurveState::Locked);

    doc.undoStack()->clear();
    doc.newDocument();
  }

  void curvesTheSolverMovedComeEvaluatedByItsWorker() {
    // The GUI thread only draws: a live-solver snapshot brings the moved curves' points
    // evaluated on the worker, and drawing them evaluates nothing here.
    cw::app::MainWindow w(recovery_.path());
    QString error;
    QVERIFY2(showBunnyNetwork(w, &error), qPrintable(error));
    cw::commands::Document& doc = w.document();
    const int c = unpinnedCurve(doc.network());
    QVERIFY(c >= 0);
    doc.setNetworkLive(withCurveMoved(doc.network(), c));
    cw::commands::LiveSolver& solver = w.solver();
    int folds = 0, taken = 0, evaluatedHere = 0;
    QObject::connect(&solver, &cw::commands::LiveSolver::stepped, &w, [&] {
      const auto snap = solver.latestSnapshot();
      if (!snap || snap->network == doc.network()) return;
      doc.setNetworkLive(snap->network);
      ++folds;
      taken += w.networkWiring().curvesTakenFromSolverByLastDraw();
      evaluatedHere += w.networkWiring().curvesEvaluatedByLastDraw();
    });
    solver.start(doc.surface(), doc.network(), {c});
    QElapsedTimer t;
    t.start();
    const auto settled = [&] {
      const auto snap = solver.latestSnapshot();
      return snap && snap->converged && snap->network == doc.network();
    };
    while (!settled() && t.elapsed() < 20000) QTest::qWait(10);
    solver.stop();
    QVERIFY(settled());
    QVERIFY(folds >= 1);
    QCOMPARE(taken, folds);  // one moved curve a step, taken as the worker evaluated it
    QCOMPARE(evaluatedHere, 0);
    const double size = doc.surface()->scale();
    QVERIFY(closeDisplay(w.view().network(), evaluatedAnew(doc), 1e-9 * size));
    doc.undoStack()->clear();
    doc.newDocument();
  }

  void aFrameHoldsTheLiveSolverUntilItIsOnScreen() {
    // While the renderer draws a frame the live solver waits (a software renderer's threads
    // need the cores); once the frame is shown it goes on.
    cw::app::MainWindow w(recovery_.path());
    QString error;
    QVERIFY2(showBunnyNetwork(w, &error), qPrintable(error));
    cw::commands::LiveSolver& solver = w.solver();
    int submitted = 0, heldWhileDrawn = 0;
    // Connected after the window's own wiring, so it sees the hold that wiring set.
    QObject::connect(&w.view(), &cw::views::SurfaceView::frameSubmitted, &w, [&] {
      ++submitted;
      heldWhileDrawn += solver.holding();
    });
    QVERIFY(!solver.holding());
    w.view().requestFrame();
    QTRY_VERIFY_WITH_TIMEOUT(submitted >= 1, 10000);
    QCOMPARE(heldWhileDrawn, submitted);
    QTRY_VERIFY_WITH_TIMEOUT(!solver.holding(), 10000);  // lifted when the frame was shown
    w.view().requestFrame();
    QTRY_VERIFY_WITH_TIMEOUT(submitted >= 2, 10000);
    QCOMPARE(heldWhileDrawn, submitted);
    QTRY_VERIFY_WITH_TIMEOUT(!solver.holding(), 10000);
  }

  void aNewDisplayLevelIsBuiltOffTheGuiThread() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QString error;
    QVERIFY2(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/bunny.obj"), &error), qPrintable(error));
    cw::commands::Document& doc = w.document();
    const auto surface = doc.surface();
    const int level = doc.project().parameters.displaySubdivisionLevel;
    QVERIFY(w.view().shows(surface.get(), level));  // built by the opening worker, shown at once
    const QImage before = w.view().grabView();

    // One level finer: four times the triangles, never built before.
    const int finer = level + 1;
    QVERIFY(!surface->hasSharedTessellation(finer));
    cw::core::ProjectParameters p = doc.project().parameters;
    p.displaySubdivisionLevel = finer;
    doc.setParameters(p);
    // The change returns to the event loop before the level is built: had the GUI thread
    // built it, it would be shown by now.
    QVERIFY(w.surfaceDisplay().preparing());
    QVERIFY(w.view().shows(surface.get(), level));  // the old level is drawn meanwhile
    QElapsedTimer clock;
    clock.start();
    QTRY_VERIFY_WITH_TIMEOUT(w.view().shows(surface.get(), finer), 60000);
    qInfo() << "level" << finer << "built and shown after" << clock.elapsed() << "ms";
    QVERIFY(surface->hasSharedTessellation(finer));
    QVERIFY(!w.surfaceDisplay().preparing());
    const QImage after = w.view().grabView();
    cw::test::saveShot(before, "bunny_display_level.png");
    cw::test::saveShot(after, "bunny_display_level_up.png");
    QVERIFY(!after.isNull());
    // The same bunny, framed the same: only the finer shading and silhouette may differ.
    QVERIFY(cw::test::differingPixels(before, after) < before.width() * before.height() / 50);

    doc.undoStack()->undo();  // back to a level built already: shown at once
    QVERIFY(w.view().shows(surface.get(), level));
    doc.undoStack()->clear();
    doc.newDocument();
  }
};

QTEST_MAIN(NetworkRedrawTest)
#include "network_redraw_test.moc"
