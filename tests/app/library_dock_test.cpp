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
#include <QMessageBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QToolButton>
#include <QWheelEvent>
#include <cmath>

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

/** Closes the next modal message box that opens (a refused edit reports itself in one). */
void dismissNextMessageBox(QString* text) {
  QTimer::singleShot(100, [text] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box) return dismissNextMessageBox(text);
    *text = box->text();
    box->accept();
  });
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
    // On a closed curve a plain click goes into the nearest segment, not after the last point
    // (the curve would then cross itself on its way back to the first).
    const QPoint between = (target + clicks[2]) / 2 + QPoint(0, 3);
    QTest::mouseClick(canvas, Qt::LeftButton, {}, between);
    QCOMPARE(int(pts().size()), 5);
    QVERIFY(near(pts()[2], canvas->toCurve(between)));
    stack->undo();
    QCOMPARE(int(pts().size()), 4);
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

  void listButtonsDuplicateRenameReorderDelete() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* dock = w.findChild<CurveLibraryDock*>();
    cw::commands::Document& doc = w.document();
    addFromMenu(dock, "Wave");
    addFromMenu(dock, "Teardrop");
    auto click = [dock](const char* name) { QTest::mouseClick(dock->findChild<QToolButton*>(name), Qt::LeftButton); };
    auto names = [&doc] {
      QStringList n;
      for (const auto& c : doc.library().curves) n << QString::fromStdString(c.name);
      return n;
    };
    dock->setCurrentCurve(0);
    click("curveDuplicate");
    QCOMPARE(names(), (QStringList{"Wave", "Wave copy", "Teardrop"}));
    QCOMPARE(dock->currentCurve(), 1);
    QCOMPARE(doc.library().curves[1].controlPoints, doc.library().curves[0].controlPoints);
    // Rename by editing the list item, as a double-click and typing would.
    dock->curveList()->item(1)->setText("Ripple");
    QCOMPARE(names(), (QStringList{"Wave", "Ripple", "Teardrop"}));
    QString refusal;
    dismissNextMessageBox(&refusal);
    dock->curveList()->item(1)->setText("Teardrop");  // taken: refused, the list shows the old name
    QCOMPARE(refusal, QString("there is already a curve named 'Teardrop'"));
    QCOMPARE(names(), (QStringList{"Wave", "Ripple", "Teardrop"}));
    QCOMPARE(dock->curveList()->item(1)->text(), QString("Ripple"));
    click("curveDown");
    QCOMPARE(names(), (QStringList{"Wave", "Teardrop", "Ripple"}));
    QCOMPARE(dock->currentCurve(), 2);
    click("curveUp");
    click("curveUp");
    QCOMPARE(names(), (QStringList{"Ripple", "Wave", "Teardrop"}));
    click("curveDelete");
    QCOMPARE(names(), (QStringList{"Wave", "Teardrop"}));
    w.document().undoStack()->undo();
    QCOMPARE(names(), (QStringList{"Ripple", "Wave", "Teardrop"}));
    QCOMPARE(dock->curveList()->count(), 3);
    QVERIFY(!dock->curveList()->item(0)->icon().isNull());  // thumbnails
    w.document().undoStack()->clear();
    w.document().newDocument();
  }

  void canvasZoomPanAndSnap() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* dock = w.findChild<CurveLibraryDock*>();
    addFromMenu(dock, "New Empty Curve");
    CurveCanvas* canvas = dock->canvas();
    const QPoint c = canvas->rect().center();

    // Wheel: zoom in about the cursor, which keeps the point under it in place.
    const QPoint at = c + QPoint(60, -30);
    const Eigen::Vector2d under = canvas->toCurve(at);
    const double zoom = canvas->zoom();
    QWheelEvent wheel(QPointF(at), canvas->mapToGlobal(QPointF(at)), QPoint(), QPoint(0, 240), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(canvas, &wheel);
    QVERIFY(std::abs(canvas->zoom() / zoom - 1.44) < 1e-9);
    QVERIFY(near(canvas->toCurve(at), under));

    // Middle drag pans: the curve point under the cursor follows it.
    const Eigen::Vector2d before = canvas->toCurve(c);
    QTest::mousePress(canvas, Qt::MiddleButton, {}, c);
    QMouseEvent move(QEvent::MouseMove, c + QPoint(40, 25), canvas->mapToGlobal(c + QPoint(40, 25)), Qt::NoButton,
                     Qt::MiddleButton, Qt::NoModifier);
    QApplication::sendEvent(canvas, &move);
    QTest::mouseRelease(canvas, Qt::MiddleButton, {}, c + QPoint(40, 25));
    QVERIFY(near(canvas->toCurve(c + QPoint(40, 25)), before));
    QCOMPARE(int(w.document().library().curves[0].controlPoints.size()), 0);  // panning adds nothing

    // Snap: a click lands on the nearest grid crossing.
    QTest::mouseClick(dock->findChild<QCheckBox*>("canvasSnap"), Qt::LeftButton);
    QVERIFY(canvas->snapToGrid());
    const QPoint off = c + QPoint(13, 7);
    QTest::mouseClick(canvas, Qt::LeftButton, {}, off);
    const Eigen::Vector2d p = w.document().library().curves[0].controlPoints.at(0);
    const double g = canvas->gridSpacing();
    const Eigen::Vector2d raw = canvas->toCurve(off);
    QVERIFY(near(p, Eigen::Vector2d(std::round(raw.x() / g) * g, std::round(raw.y() / g) * g)));
    QVERIFY(!near(p, raw));

    // Fit brings the curve's points into view.
    QTest::mouseClick(canvas, Qt::LeftButton, {}, off + QPoint(30, 30));
    QTest::mouseClick(canvas, Qt::LeftButton, {}, off + QPoint(-50, 40));
    QTest::mouseClick(dock->findChild<QToolButton*>("canvasFit"), Qt::LeftButton);
    for (const auto& q : w.document().library().curves[0].controlPoints)
      QVERIFY(canvas->rect().contains(canvas->toWidget(q).toPoint()));
    w.document().undoStack()->clear();
    w.document().newDocument();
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
    saveShot(cw::views::grabWidget(w), "main_window_library.png");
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
