// The manual layout scenario as a designer does it, with real mouse events on the 3D view:
// place three circles on the sphere, connect two, drag the third; undo back to the start and
// redo to the end; save, reload, compare.
#include "app/gui/main_window.h"
#include "commands/document.h"
#include "commands/live_solver.h"
#include "core/solver/network_queries.h"
#include "core/surface/limit_surface.h"
#include "plugins/manual/manual_mode.h"
#include "plugins/manual/manual_panel.h"
#include "views/surface_view.h"
#include "tests/app/gui_test_support.h"

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QLabel>
#include <QMouseEvent>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>

using cw::plugins::ManualMode;

namespace {

void saveShot(cw::app::MainWindow& w, const QString& name) {
  QDir().mkpath(CURVEWORK_SCREENSHOT_DIR);
  QTest::qWait(30);
  cw::views::grabWidget(w).save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/") + name);
}

void moveTo(QWidget* view, const QPoint& p, Qt::MouseButtons buttons) {
  QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, buttons, Qt::NoModifier);
  QApplication::sendEvent(view, &move);
}

/** A press-drag-release with intermediate moves, as a hand makes it. */
void dragOnView(QWidget* view, const QPoint& from, const QPoint& to, int steps = 8, int holdMs = 0) {
  QTest::mousePress(view, Qt::LeftButton, {}, from);
  for (int i = 1; i <= steps; ++i) {
    moveTo(view, from + (to - from) * i / steps, Qt::LeftButton);
    QTest::qWait(15);
  }
  QTest::qWait(holdMs);  // the hand rests at the end of the drag before letting go
  QTest::mouseRelease(view, Qt::LeftButton, {}, to);
}

/** Lets the solver relax (up to a bound), then folds the result into the last step. */
void settle(cw::app::MainWindow& w, ManualMode& mode, int ms = 15000) {
  QElapsedTimer t;
  t.start();
  while (mode.solving() && t.elapsed() < ms) QTest::qWait(20);
  w.settleMode();
}

/** A screen point on a curve's tube: its vertex `v`, lifted as drawn. */
QPoint onCurve(cw::app::MainWindow& w, int curve, int v) {
  const auto& doc = w.document();
  auto surface = doc.surface();
  const auto e = surface->evaluate(doc.network().curve(curve).points[v]);
  return w.view().project(e.x + 0.5 * doc.network().parameters().rodRadius * e.normal);
}

}  // namespace

class ManualModeTest : public QObject {
  Q_OBJECT
  QTemporaryDir recovery_;

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("CurveworkTest");
  }

  void placeConnectDragUndoRedoSaveReload() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QString error;
    QVERIFY2(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj"), &error), qPrintable(error));
    w.document().addPresetCurve("Circle");
    QVERIFY(w.activateMode("manual"));
    auto* mode = dynamic_cast<ManualMode*>(w.modes().active());
    QVERIFY(mode);
    QWidget* view = &w.view();
    QTest::qWait(50);

    std::vector<cw::core::Network> states{w.document().network()};
    const int stepsBefore = w.document().undoStack()->index();

    // Three circles, each: press where it goes, drag to size it.
    mode->setTool(ManualMode::Tool::Place);
    const QPoint c = view->rect().center();
    const QPoint spots[] = {c + QPoint(-75, -60), c + QPoint(75, -60), c + QPoint(0, 120)};
    for (int i = 0; i < 3; ++i) {
      dragOnView(view, spots[i], spots[i] + QPoint(45, 0));
      settle(w, *mode);
      QCOMPARE(w.document().network().curveCount(), i + 1);
      states.push_back(w.document().network());
      saveShot(w, QStringLiteral("manual_%1_placed.png").arg(i + 1));
    }
    // Each grew from its small start toward the size dragged out.
    for (int i = 0; i < 3; ++i) {
      const auto& curve = w.document().network().curve(i);
      QVERIFY(curve.targetScale.has_value());
      QVERIFY2(curve.scale > 0.6 * *curve.targetScale, qPrintable(QString::number(curve.scale / *curve.targetScale)));
    }

    // Connect circle 0 and circle 1: a point on each.
    mode->setTool(ManualMode::Tool::Connect);
    QTest::mouseClick(view, Qt::LeftButton, {}, onCurve(w, 0, 0));
    QTest::mouseClick(view, Qt::LeftButton, {}, onCurve(w, 1, 19));
    QCOMPARE(int(w.document().network().connections().size()), 1);
    settle(w, *mode, 30000);
    states.push_back(w.document().network());
    saveShot(w, "manual_4_connected.png");
    {
      // The contact spring brought the two points together.
      const auto& net = w.document().network();
      auto surface = w.document().surface();
      cw::core::LimitSurfaceEmbedding emb(*surface);
      const auto& k = net.connections()[0];
      const auto a = cw::core::pointAtParameter(net.curve(k.curveA), cw::core::curvePositions(emb, net.curve(k.curveA)), k.tA);
      const auto b = cw::core::pointAtParameter(net.curve(k.curveB), cw::core::curvePositions(emb, net.curve(k.curveB)), k.tB);
      QVERIFY2((a - b).norm() < 1e-2 * surface->scale(), qPrintable(QString::number((a - b).norm())));
    }

    // A click selects without an edit: no undo step, nothing moves, and neither the window nor
    // the 3D view changes size under the pointer.
    mode->setTool(ManualMode::Tool::Select);
    const QSize windowSize = w.size(), viewSize = view->size();
    const int stepsNow = w.document().undoStack()->index();
    const cw::core::Network unmoved = w.document().network();
    QTest::mouseClick(view, Qt::LeftButton, {}, onCurve(w, 1, 5));
    QCOMPARE(mode->selected().value_or(-1), 1);
    QTest::qWait(200);
    QVERIFY(!mode->solving());
    QCOMPARE(w.document().undoStack()->index(), stepsNow);
    QVERIFY(w.document().network() == unmoved);
    QCOMPARE(w.size(), windowSize);
    QCOMPARE(view->size(), viewSize);

    // Drag circle 2 with the Select tool: its point follows the pointer.
    const QPoint grab = onCurve(w, 2, 10);
    const auto before = w.document().network().curve(2).points;
    auto surface = w.document().surface();
    const Eigen::Vector3d startPoint = surface->position(before[10]);
    Eigen::Vector3d target;
    QVERIFY(w.view().pickSurface(grab + QPoint(0, 70), &target));
    dragOnView(view, grab, grab + QPoint(0, 70), 12, 400);
    QCOMPARE(mode->selected().value_or(-1), 2);
    settle(w, *mode);
    // The grabbed point followed the pointer most of the way.
    const Eigen::Vector3d endPoint = surface->position(w.document().network().curve(2).points[10]);
    QVERIFY2((endPoint - target).norm() < 0.35 * (startPoint - target).norm(),
             qPrintable(QString("moved %1 of %2").arg((endPoint - startPoint).norm()).arg((target - startPoint).norm())));
    QVERIFY(w.document().network().pulls().empty());  // the drag's pull ended with it
    states.push_back(w.document().network());
    saveShot(w, "manual_5_dragged.png");

    const int actions = w.document().undoStack()->index() - stepsBefore;
    QCOMPARE(actions, 5);
    // Undo with the shortcut, one action at a time, back to the start.
    for (int i = static_cast<int>(states.size()) - 2; i >= 0; --i) {
      QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
      QVERIFY2(w.document().network() == states[i], qPrintable(QString("after undo to state %1").arg(i)));
    }
    saveShot(w, "manual_6_undone.png");
    for (std::size_t i = 1; i < states.size(); ++i) {
      QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
      QVERIFY2(w.document().network() == states[i], qPrintable(QString("after redo to state %1").arg(i)));
    }
    QVERIFY(w.document().network() == states.back());

    QTemporaryDir dir;
    QVERIFY2(w.savePath(dir.filePath("manual.cwk"), &error), qPrintable(error));
    cw::commands::Document reloaded;
    reloaded.open(dir.filePath("manual.cwk"));
    QVERIFY(reloaded.project() == w.document().project());
    QVERIFY(!w.isWindowModified());
    w.document().newDocument();
  }

  void placeShowsTheCurveWhileDragging() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QString error;
    QVERIFY(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj"), &error));
    w.document().addPresetCurve("Circle");
    QVERIFY(w.activateMode("manual"));
    auto* mode = dynamic_cast<ManualMode*>(w.modes().active());
    mode->setTool(ManualMode::Tool::Place);
    auto* view = &w.view();
    QTest::qWait(50);
    const QImage before = w.view().grabView();
    const QPoint c = view->rect().center(), to = c + QPoint(60, 0);
    Eigen::Vector3d press, end;
    QVERIFY(w.view().pickSurface(c, &press) && w.view().pickSurface(to, &end));
    QTest::mousePress(view, Qt::LeftButton, {}, c);
    for (int i = 1; i <= 6; ++i) {
      moveTo(view, c + (to - c) * i / 6, Qt::LeftButton);
      QTest::qWait(15);
    }
    // The circle as it will be: its samples, around the press point, the drag's size across.
    const auto& preview = mode->placePreview();
    QCOMPARE(int(preview.size()), w.document().library().curves[0].sampleCount);
    const double size = (end - press).norm();
    for (const Eigen::Vector3d& p : preview) {
      const double r = (p - press).norm();
      QVERIFY2(r > 0.4 * size && r < 0.6 * size, qPrintable(QString("%1 of %2").arg(r).arg(size)));
    }
    QCOMPARE(w.document().network().curveCount(), 0);  // nothing placed yet
    QTest::qWait(30);
    const QImage during = w.view().grabView();
    during.save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/manual_place_preview.png"));
    QVERIFY(cw::test::differingPixels(before, during) > 200);
    QTest::mouseRelease(view, Qt::LeftButton, {}, to);
    QVERIFY(mode->placePreview().empty());
    QCOMPARE(w.document().network().curveCount(), 1);
    settle(w, *mode);
    w.document().undoStack()->clear();
    w.document().newDocument();
  }

  void openShowsOnlyTheNewProject() {
    // Project B: one Teardrop in its library, nothing placed.
    QTemporaryDir dir;
    {
      cw::commands::Document b;
      b.importMesh(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj"));
      b.addPresetCurve("Teardrop");
      b.save(dir.filePath("b.cwk"));
    }
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QString error;
    QVERIFY(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj"), &error));
    w.document().addPresetCurve("Circle");
    w.document().addPresetCurve("Heart");
    QVERIFY(w.activateMode("manual"));
    auto* mode = dynamic_cast<ManualMode*>(w.modes().active());
    QWidget* view = &w.view();
    auto* box = w.findChild<QComboBox*>("libraryCurve");
    auto* panel = w.findChild<cw::plugins::ManualPanel*>();
    QVERIFY(panel);
    auto* solver = panel->findChild<QLabel*>("solverStatus");
    QVERIFY(box && solver);
    QCOMPARE(box->count(), 2);
    mode->setTool(ManualMode::Tool::Place);
    QTest::qWait(50);
    const QPoint c = view->rect().center();
    dragOnView(view, c, c + QPoint(45, 0));
    QCOMPARE(w.document().network().curveCount(), 1);
    QTRY_VERIFY_WITH_TIMEOUT(solver->text() != QStringLiteral("Solver idle"), 10000);  // the solver reported
    settle(w, *mode);

    // Opening B leaves nothing of A on show, and Place places B's curve.
    QVERIFY2(w.openPath(dir.filePath("b.cwk"), &error), qPrintable(error));
    QCOMPARE(box->count(), 1);
    QCOMPARE(box->itemText(0), QStringLiteral("Teardrop"));
    QCOMPARE(solver->text(), QStringLiteral("Solver idle"));
    QTest::qWait(50);
    dragOnView(view, c, c + QPoint(45, 0));
    settle(w, *mode);
    QCOMPARE(w.document().network().curveCount(), 1);
    QVERIFY(w.document().undoStack()->undoText().contains("Teardrop"));

    // An empty library says so in the box.
    w.document().newDocument();
    QCOMPARE(box->count(), 0);
    QVERIFY(box->placeholderText().contains("empty"));
  }

  void extrudePinRotateLockDeleteAndUndoThemAll() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QString error;
    QVERIFY(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj"), &error));
    w.document().addPresetCurve("Circle");
    w.document().addPresetCurve("S-scroll");
    QVERIFY(w.activateMode("manual"));
    auto* mode = dynamic_cast<ManualMode*>(w.modes().active());
    QWidget* view = &w.view();
    QTest::qWait(50);
    const cw::core::Network start = w.document().network();
    const int base = w.document().undoStack()->index();

    mode->setTool(ManualMode::Tool::Place);
    const QPoint c = view->rect().center();
    dragOnView(view, c + QPoint(-40, 0), c + QPoint(5, 0));
    settle(w, *mode);
    QCOMPARE(w.document().network().curveCount(), 1);

    // Extrude an S-scroll from the circle's right-hand point: a new curve, connected there.
    mode->setLibraryCurve(1);
    mode->setTool(ManualMode::Tool::Extrude);
    const QPoint from = onCurve(w, 0, 0);
    dragOnView(view, from, from + QPoint(60, -20));
    settle(w, *mode, 20000);
    QVERIFY2(w.document().network().curveCount() == 2, qPrintable(w.statusBar()->currentMessage()));
    QCOMPARE(int(w.document().network().connections().size()), 1);
    const auto& k = w.document().network().connections()[0];
    QCOMPARE(k.curveA, 1);
    QCOMPARE(k.curveB, 0);
    QVERIFY(k.angle.has_value());
    saveShot(w, "manual_extruded.png");

    // Pin the circle's vertex 10 where it is.
    mode->setTool(ManualMode::Tool::Pin);
    QTest::mouseClick(view, Qt::LeftButton, {}, onCurve(w, 0, 10));
    QCOMPARE(int(w.document().network().pins().size()), 1);
    QCOMPARE(w.document().network().pins()[0].curve, 0);

    // Rotate the S-scroll a quarter turn about its centre, with the mouse.
    mode->setTool(ManualMode::Tool::Rotate);
    const auto before = w.document().network().curve(1).points;
    const QPoint grip = onCurve(w, 1, 30);
    dragOnView(view, grip, grip + QPoint(-30, 40), 10, 300);
    settle(w, *mode);
    QVERIFY(w.document().network().curve(1).points != before);
    QCOMPARE(mode->selected().value_or(-1), 1);

    // L locks the selected curve, Delete removes it (with its connection).
    QTest::keyClick(view, Qt::Key_L);
    QVERIFY(w.document().network().isLocked(1));
    QTest::keyClick(view, Qt::Key_Delete);
    QCOMPARE(w.document().network().curveCount(), 1);
    QVERIFY(w.document().network().connections().empty());
    saveShot(w, "manual_deleted.png");

    const int actions = w.document().undoStack()->index() - base;
    QCOMPARE(actions, 6);  // place, extrude, pin, rotate, lock, delete
    for (int i = 0; i < actions; ++i) QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(w.document().network() == start);
    w.document().newDocument();
  }
};

int main(int argc, char** argv) {
  cw::views::SurfaceView::useVtkSurfaceFormat();
  QApplication app(argc, argv);
  ManualModeTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "manual_mode_test.moc"
