// The Curve Library dock in the real window under Xvfb: control points added and dragged with
// mouse events, undo and redo through the document's stack, save and reload of the project,
// and screenshots of the dock with presets for a human to look at.
#include "app/gui/main_window.h"
#include "commands/document.h"
#include "views/curve_canvas.h"
#include "views/curve_library_dock.h"
#include "views/surface_view.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QListWidget>
#include <QMenu>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>

using cw::core::CurveLibrary;
using cw::views::CurveCanvas;
using cw::views::CurveLibraryDock;

namespace {

QString sample(const char* name) { return QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/") + name; }

void saveShot(const QImage& image, const QString& name) {
  QDir().mkpath(CURVEWORK_SCREENSHOT_DIR);
  image.save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/") + name);
}

/** Triggers an entry of the dock's Add menu, as a click on it would. */
void addFromMenu(CurveLibraryDock* dock, const QString& text) {
  auto* add = dock->findChild<QToolButton*>("curveAdd");
  QVERIFY(add && add->menu());
  for (QAction* a : add->menu()->actions())
    if (a->text() == text) return a->trigger();
  QFAIL(qPrintable("no menu entry " + text));
}

void drag(QWidget* w, QPoint from, QPoint to, int steps) {
  QTest::mousePress(w, Qt::LeftButton, {}, from);
  for (int i = 1; i <= steps; ++i) {
    const QPoint p = from + (to - from) * i / steps;
    QMouseEvent move(QEvent::MouseMove, p, w->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(w, &move);
  }
  QTest::mouseRelease(w, Qt::LeftButton, {}, to);
}

bool near(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).norm() < 1e-9; }

/** Pixels close to the canvas's spline colour (dark blue). */
int splinePixels(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.blue() > 110 && c.red() < 90 && c.green() < 110) ++n;
    }
  return n;
}

}  // namespace

class LibraryDockTest : public QObject {
  Q_OBJECT
  QTemporaryDir recovery_;

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("CurveworkTest");
  }

  void mouseEditsUndoRedoAndSurviveSaveAndReload() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QString error;
    QVERIFY2(w.openPath(sample("icosphere.obj"), &error), qPrintable(error));
    auto* dock = w.findChild<CurveLibraryDock*>();
    QVERIFY(dock);
    cw::commands::Document& doc = w.document();
    QUndoStack* stack = doc.undoStack();

    addFromMenu(dock, "New Empty Curve");
    QCOMPARE(doc.library().size(), 1);
    QCOMPARE(dock->currentCurve(), 0);
    CurveCanvas* canvas = dock->canvas();
    QVERIFY(canvas->isVisible());
    const QPoint c = canvas->rect().center();
    const QList<QPoint> clicks{c + QPoint(-80, 40), c + QPoint(-30, -50), c + QPoint(40, -40), c + QPoint(90, 30)};
    for (const QPoint& p : clicks) QTest::mouseClick(canvas, Qt::LeftButton, {}, p);
    const auto& pts = [&]() -> const std::vector<Eigen::Vector2d>& { return doc.library().curves[0].controlPoints; };
    QCOMPARE(int(pts().size()), 4);
    for (int i = 0; i < 4; ++i) QVERIFY(near(pts()[i], canvas->toCurve(clicks[i])));
    QCOMPARE(dock->library(), doc.library());  // the dock shows what the document holds

    // Drag point 1 in twelve mouse moves: one undo step.
    const CurveLibrary beforeDrag = doc.library();
    const int steps = stack->count();
    const QPoint target = clicks[1] + QPoint(25, -35);
    drag(canvas, clicks[1], target, 12);
    QCOMPARE(stack->count(), steps + 1);
    QVERIFY(near(pts()[1], canvas->toCurve(target)));
    const CurveLibrary afterDrag = doc.library();
    QVERIFY(!(afterDrag == beforeDrag));

    stack->undo();
    QCOMPARE(doc.library(), beforeDrag);
    QCOMPARE(dock->library(), beforeDrag);
    stack->redo();
    QCOMPARE(doc.library(), afterDrag);
    QCOMPARE(dock->library(), afterDrag);

    // Shift+click next to the first control-polygon edge inserts there; right-click deletes.
    const QPoint mid = (clicks[0] + target) / 2 + QPoint(2, 2);
    QTest::mouseClick(canvas, Qt::LeftButton, Qt::ShiftModifier, mid);
    QCOMPARE(int(pts().size()), 5);
    QVERIFY(near(pts()[1], canvas->toCurve(mid)));
    QTest::mouseClick(canvas, Qt::RightButton, {}, mid);
    QCOMPARE(doc.library(), afterDrag);

    // The settings row: close the curve and switch its spline type, both undoable.
    dock->findChild<QCheckBox*>("curveClosed")->click();
    QVERIFY(doc.library().curves[0].closed);
    auto* type = dock->findChild<QComboBox*>("curveSplineType");
    type->setCurrentIndex(type->findText("B-spline"));
    QCOMPARE(doc.library().curves[0].spline, cw::core::SplineType::BSpline);
    stack->undo();
    stack->undo();
    QCOMPARE(doc.library(), afterDrag);
    QVERIFY(!dock->findChild<QCheckBox*>("curveClosed")->isChecked());

    // Save, open in a fresh window: the same library, shown in its dock.
    addFromMenu(dock, "Heart");
    QCOMPARE(dock->currentCurve(), 1);
    QTemporaryDir dir;
    const QString path = dir.filePath("library.cwk");
    QVERIFY2(w.savePath(path, &error), qPrintable(error));
    const CurveLibrary saved = doc.library();
    {
      cw::app::MainWindow other(recovery_.path());
      QVERIFY2(other.openPath(path, &error), qPrintable(error));
      QCOMPARE(other.document().library(), saved);
      auto* otherDock = other.findChild<CurveLibraryDock*>();
      QCOMPARE(otherDock->library(), saved);
      QCOMPARE(otherDock->curveList()->count(), 2);
      QCOMPARE(otherDock->curveList()->item(1)->text(), QString("Heart"));
    }
    stack->clear();
    doc.newDocument();
  }

  void screenshotOfTheDockWithPresets() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* dock = w.findChild<CurveLibraryDock*>();
    for (const char* name : {"Circle", "Euler spiral", "S-scroll", "Heart", "Rose", "Milk bottle", "Zig-zag leaf"})
      addFromMenu(dock, name);
    auto* dockWidget = w.findChild<QDockWidget*>("curveLibraryDock");
    w.resizeDocks({dockWidget}, {520}, Qt::Horizontal);
    dock->setCurrentCurve(3);  // the heart
    QTest::qWait(100);
    dock->canvas()->fitToView();
    const QImage heart = dock->grab().toImage();
    saveShot(heart, "library_dock_heart.png");
    QVERIFY2(splinePixels(dock->canvas()->grab().toImage()) > 300, "the spline is not drawn");
    QCOMPARE(dock->curveList()->count(), 7);

    dock->setCurrentCurve(2);  // the S-scroll
    QTest::qWait(50);
    saveShot(dock->grab().toImage(), "library_dock_scroll.png");
    dock->setCurrentCurve(4);  // the rose
    QTest::qWait(50);
    saveShot(dock->grab().toImage(), "library_dock_rose.png");
    saveShot(w.grab().toImage(), "main_window_library.png");
    w.document().undoStack()->clear();
    w.document().newDocument();
  }
};

int main(int argc, char** argv) {
  cw::views::SurfaceView::useVtkSurfaceFormat();
  QApplication app(argc, argv);
  LibraryDockTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "library_dock_test.moc"
