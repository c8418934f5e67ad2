// The workstation driven as a person would: real window under Xvfb, shortcuts, mouse events,
// framebuffer grabs. Screenshots go to CURVEWORK_SCREENSHOT_DIR for a human to look at.
#include "app/gui/background_open.h"
#include "app/gui/main_window.h"
#include "commands/autosave.h"
#include "commands/document.h"
#include "core/library/presets.h"
#include "core/project/project.h"
#include "core/surface/limit_surface.h"
#include "plugins/layout_mode.h"
#include "plugins/inspect/inspect_mode.h"
#include "views/surface_view.h"
#include "tests/app/gui_test_support.h"

#include <QAbstractButton>
#include <QApplication>
#include <QAbstractItemView>
#include <QSettings>
#include <QLabel>
#include <QLineEdit>
#include <QFile>
#include <QFileDialog>
#include <QComboBox>
#include <QStandardPaths>
#include <QDialog>
#include <QDir>
#include <QDockWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>
#include <QTimer>
#include <QUndoStack>

namespace {

QString sample(const char* name) { return QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/") + name; }

/** The presets as a file written by another build holds them: the same curves, control points
 *  equal up to the rounding of that build's instruction set (FMA or not: 1e-12 of the unit
 *  frame the presets are drawn in). */
bool holdsThePresets(const std::vector<cw::core::LibraryCurve>& curves) {
  const std::vector<cw::core::LibraryCurve> presets = cw::core::allPresets();
  if (curves.size() != presets.size()) return false;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto &a = curves[i], &b = presets[i];
    if (a.name != b.name || a.closed != b.closed || a.spline != b.spline || a.sampleCount != b.sampleCount ||
        a.controlPoints.size() != b.controlPoints.size())
      return false;
    for (std::size_t k = 0; k < a.controlPoints.size(); ++k)
      if ((a.controlPoints[k] - b.controlPoints[k]).lpNorm<Eigen::Infinity>() > 1e-12) return false;
  }
  return true;
}

using cw::test::saveShot;

/** Share of pixels whose colour differs noticeably between two same-sized images. */
double differingShare(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return 1.0;
  const QImage x = a.convertToFormat(QImage::Format_RGB32), y = b.convertToFormat(QImage::Format_RGB32);
  qint64 differ = 0;
  for (int r = 0; r < x.height(); ++r) {
    const auto* p = reinterpret_cast<const QRgb*>(x.constScanLine(r));
    const auto* q = reinterpret_cast<const QRgb*>(y.constScanLine(r));
    for (int c = 0; c < x.width(); ++c) {
      const int d = std::abs(qRed(p[c]) - qRed(q[c])) + std::abs(qGreen(p[c]) - qGreen(q[c])) +
                    std::abs(qBlue(p[c]) - qBlue(q[c]));
      if (d > 24) ++differ;
    }
  }
  return double(differ) / (double(x.width()) * x.height());
}

/** Clicks `buttonText` in the next modal message box that opens. */
void answerNextMessageBox(const QString& buttonText) {
  QTimer::singleShot(200, [buttonText] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box) return answerNextMessageBox(buttonText);  // not open yet: try again shortly
    for (QAbstractButton* b : box->buttons())
      if (b->text().remove('&') == buttonText) return b->click();
  });
}

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT
  QTemporaryDir recovery_;

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // settings and recent files go to a test location
    QApplication::setOrganizationName("CurveworkTest");
  }

  void drawsTheBunnyAndTheImageFollowsTheCamera() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTest::qWait(100);
    const QImage background = w.view().grabView();
    QVERIFY(!background.isNull());

    QString error;
    QVERIFY2(w.openPath(sample("bunny.obj"), &error), qPrintable(error));
    QTest::qWait(100);
    const QImage front = w.view().grabView();
    saveShot(front, "bunny_view.png");
    saveShot(cw::views::grabWidget(w), "main_window_bunny.png");
    const double covered = differingShare(background, front);
    QVERIFY2(covered > 0.10, qPrintable(QString("only %1 of pixels show the surface").arg(covered)));
    QVERIFY2(covered < 0.90, qPrintable(QString("%1 of pixels changed: the view is not framed").arg(covered)));

    // A real drag with the left button orbits the camera.
    QWidget* view = &w.view();
    const QPoint c = view->rect().center();
    QTest::mousePress(view, Qt::LeftButton, {}, c);
    for (int i = 1; i <= 10; ++i) {
      QMouseEvent move(QEvent::MouseMove, c + QPoint(12 * i, 3 * i), view->mapToGlobal(c + QPoint(12 * i, 3 * i)),
                       Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(view, &move);
    }
    QTest::mouseRelease(view, Qt::LeftButton, {}, c + QPoint(120, 30));
    QTest::qWait(50);
    const QImage rotated = w.view().grabView();
    saveShot(rotated, "bunny_rotated.png");
    QVERIFY2(differingShare(front, rotated) > 0.02, "the image did not change after a camera drag");

    // The control mesh toggle draws the wireframe on top.
    w.view().resetCamera();
    const QImage plain = w.view().grabView();
    w.view().setControlMeshVisible(true);
    const QImage wire = w.view().grabView();
    saveShot(wire, "bunny_control_mesh.png");
    QVERIFY(differingShare(plain, wire) > 0.01);

    w.document().undoStack()->clear();  // nothing to ask about on close
    w.document().newDocument();
  }

  void layoutHoldsThroughModesPanelsAndResets() {
    // A 1280 x 800 screen's window: nothing the designer does resizes it, no dock draws over
    // another, and the 3D view is the largest area.
    cw::app::MainWindow w(recovery_.path());
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QString error;
    QVERIFY2(w.openPath(sample("bunny.obj"), &error), qPrintable(error));
    const QSize size = w.size();
    auto check = [&](const char* after) {
      QTest::qWait(50);
      QVERIFY2(w.size() == size, qPrintable(QStringLiteral("%1: %2 x %3").arg(after).arg(w.width()).arg(w.height())));
      QList<QDockWidget*> shown;
      for (QDockWidget* d : w.findChildren<QDockWidget*>())
        if (d->isVisible() && !d->visibleRegion().isEmpty()) shown << d;
      const int viewArea = w.view().width() * w.view().height();
      for (int i = 0; i < shown.size(); ++i) {
        const QRect a = shown[i]->geometry();
        QVERIFY2(a.width() * a.height() < viewArea, qPrintable(shown[i]->objectName() + " is larger than the view"));
        // A dock's content fits inside its dock: it scrolls rather than draws past the edge.
        const QWidget* content = shown[i]->widget();
        QVERIFY2(shown[i]->rect().contains(content->geometry()), qPrintable(shown[i]->objectName() + " overflows"));
        for (int j = i + 1; j < shown.size(); ++j)
          QVERIFY2(!a.intersects(shown[j]->geometry()),
                   qPrintable(QStringLiteral("%1 overlaps %2 %3").arg(shown[i]->objectName(), shown[j]->objectName(), after)));
      }
    };
    check("opening");
    for (const auto& mode : w.modes().modes()) {
      QVERIFY(w.activateMode(mode->id()));
      check(qPrintable(mode->id()));
    }
    for (const std::string& name : cw::core::presetNames()) w.document().addPresetCurve(QString::fromStdString(name));
    check("a full library");
    QVERIFY(w.activateMode("manual"));
    check("manual with a full library");
    auto* analysis = w.findChild<QDockWidget*>("analysisDock");
    QVERIFY2(analysis->height() > 250, qPrintable(QString::number(analysis->height())));
    saveShot(cw::views::grabWidget(w), "main_window_1280x800.png");

    // View > Reset Layout brings a closed and a floated dock back where they started.
    auto* library = w.findChild<QDockWidget*>("curveLibraryDock");
    const QRect libraryAt = library->geometry();
    library->close();
    analysis->setFloating(true);
    QAction* reset = w.findChild<QAction*>("resetLayout");
    QVERIFY(reset);
    reset->trigger();
    QTest::qWait(50);
    QVERIFY(library->isVisible() && !analysis->isFloating());
    QCOMPARE(w.dockWidgetArea(library), Qt::LeftDockWidgetArea);
    QVERIFY2(std::abs(library->width() - libraryAt.width()) < 30, qPrintable(QString::number(library->width())));
    check("reset layout");

    // The next session's window opens as this one closed: here with the energy dock hidden.
    w.findChild<QDockWidget*>("energyDock")->hide();
    w.document().undoStack()->clear();
    w.document().newDocument();
    QVERIFY(w.close());
    cw::app::MainWindow next(recovery_.path());
    QVERIFY(next.restoreSession());
    next.show();
    QVERIFY(QTest::qWaitForWindowExposed(&next));
    QCOMPARE(next.size(), size);
    QVERIFY(next.findChild<QDockWidget*>("energyDock")->isHidden());
    QVERIFY(next.findChild<QDockWidget*>("curveLibraryDock")->isVisible());
    next.resetLayout();
    QVERIFY(next.findChild<QDockWidget*>("energyDock")->isVisible());
  }

  void firstStartHasThePresetsAndTheSampleProjectShowsANetwork() {
    cw::app::MainWindow w(recovery_.path());
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.startNewProject();  // what the application does on start
    QCOMPARE(w.document().library().curves, cw::core::allPresets());
    QVERIFY(!w.isWindowModified());
    QVERIFY(w.statusBar()->currentMessage().contains("import a mesh"));
    // The sample project `./build.sh run` opens: packed circles on the bunny, presets at hand.
    QString error;
    QVERIFY2(w.openPath(sample("bunny-network.cwk"), &error), qPrintable(error));
    QVERIFY(w.document().network().curveCount() >= 20);
    QVERIFY(holdsThePresets(w.document().library().curves));
    QTest::qWait(100);
    const QImage shot = cw::views::grabWidget(w);
    saveShot(shot, "main_window_sample_project.png");
    // The tubes are drawn: a curve point of the network picks its curve.
    const auto surface = w.document().surface();
    int picked = 0;
    for (int c = 0; c < w.document().network().curveCount(); ++c) {
      const auto e = surface->evaluate(w.document().network().curve(c).points[0]);
      const QPoint at = w.view().project(e.x + 0.5 * w.document().network().parameters().rodRadius * e.normal);
      if (w.view().rect().contains(at) && w.view().pickCurve(at, nullptr) == c) ++picked;
    }
    QVERIFY2(picked >= 5, qPrintable(QString::number(picked)));
  }

  void openingAProjectBuildsItsSurfaceWhileTheWindowKeepsRunning() {
    cw::app::MainWindow w(recovery_.path());
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // A timer stands for everything the event loop does (drawing, the solver's snapshots): it
    // ticks while the bunny's limit surface is built, which takes well over 100 ms.
    int ticks = 0;
    QTimer timer;
    connect(&timer, &QTimer::timeout, [&ticks] { ++ticks; });
    timer.start(5);
    QString error;
    QVERIFY2(w.openPath(sample("bunny-network.cwk"), &error), qPrintable(error));
    timer.stop();
    QVERIFY2(ticks >= 10, qPrintable(QString::number(ticks)));
    QVERIFY(w.document().project() == cw::core::loadProject(sample("bunny-network.cwk").toStdString()));
    QVERIFY(w.document().surface());
    QCOMPARE(w.document().surface()->faceCount(), w.document().mesh().faceCount());
    QVERIFY(!w.isWindowModified());
    // The worker also builds what the view draws, so the GUI thread only draws it.
    {
      QString why;
      const auto opened = cw::app::openInBackground(&w, sample("bunny-network.cwk"), &why);
      QVERIFY2(opened && opened->surface, qPrintable(why));
      const int level = opened->project.parameters.displaySubdivisionLevel;
      for (int drawn : cw::views::SurfaceView::drawnLevels(level)) QVERIFY(opened->surface->hasSharedTessellation(drawn));
      QCOMPARE(cw::views::SurfaceView::drawnLevels(level).size(), std::size_t(2));  // and the coarse stand-in
    }
    // A file it refuses: the reason, and the open project stays.
    QTemporaryDir dir;
    QFile bad(dir.filePath("truncated.cwk"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("{\"format\": \"curvework-project\", \"version\": 1, \"mesh\"");
    bad.close();
    QVERIFY(!w.openPath(bad.fileName(), &error));
    QVERIFY2(error.contains("malformed"), qPrintable(error));
    QVERIFY(w.document().network().curveCount() > 0);
    // Importing a mesh builds its surface on the worker too.
    ticks = 0;
    timer.start(5);
    QVERIFY2(w.openPath(sample("bunny.obj"), &error), qPrintable(error));
    timer.stop();
    QVERIFY2(ticks >= 10, qPrintable(QString::number(ticks)));
    QCOMPARE(w.document().mesh().vertexCount(), 1839);
    QCOMPARE(w.document().surface()->faceCount(), w.document().mesh().faceCount());
    w.document().newDocument();
  }

  void helpMenuShowsTheQuickStartAndClosesWithEscape() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QList<QAction*> menus = w.menuBar()->actions();
    QVERIFY(menus.last()->text().contains("Help"));
    QAction* quick = w.findChild<QAction*>("quickStart");
    QVERIFY(quick);
    quick->trigger();
    auto* dialog = w.findChild<QDialog*>("quickStartDialog");
    QVERIFY(dialog && dialog->isVisible());
    const QString text = dialog->findChild<QTextBrowser*>("quickStartText")->toPlainText();
    for (const char* needed : {"Ctrl+I", "Ctrl+E", "Place", "Analysis", "Compare", "Reset Layout"})
      QVERIFY2(text.contains(needed), needed);
    // Every shortcut it names is one the window has.
    QStringList shortcuts;
    for (QAction* a : w.findChildren<QAction*>())
      for (const QKeySequence& k : a->shortcuts()) shortcuts << k.toString();
    for (const char* named : {"Ctrl+I", "Ctrl+O", "Ctrl+E", "Ctrl+S", "Ctrl+Z", "Ctrl+Shift+Z", "Ctrl+R", "Ctrl+W",
                              "Ctrl+Shift+P"})
      QVERIFY2(shortcuts.contains(named), named);
    saveShot(dialog->grab().toImage(), "quick_start.png");
    dialog->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(dialog));
    QTest::keyClick(dialog, Qt::Key_Escape);
    QVERIFY(!dialog->isVisible());
  }

  void smallThingsACadUserExpects() {
    QTemporaryDir dir;
    QSettings().setValue("paths/lastDirectory", dir.path());
    QSettings().remove("recentFiles");
    cw::app::MainWindow w(recovery_.path());
    w.resize(1280, 800);
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));

    // A combo box's choices drop down below it, not over it.
    auto* combo = w.findChild<QComboBox*>("curveSplineType");
    QVERIFY(combo && combo->isVisible());
    combo->showPopup();
    QTest::qWait(50);
    QWidget* popup = combo->view()->window();
    QVERIFY(popup->isVisible());
    QVERIFY2(popup->geometry().top() >= combo->mapToGlobal(QPoint(0, combo->height())).y() - 2,
             qPrintable(QString("popup at %1, box bottom at %2").arg(popup->geometry().top())
                            .arg(combo->mapToGlobal(QPoint(0, combo->height())).y())));
    combo->hidePopup();

    // File dialogs open where the last chosen file was, and remember the next choice.
    QDir(dir.path()).mkdir("meshes");
    const QString mesh = dir.filePath("meshes/ico.obj");
    QVERIFY(QFile::copy(sample("icosphere.obj"), mesh));
    QString openedIn;
    QTimer poll;  // the dialog is modal: answer it from the event loop once it is up
    poll.setInterval(50);
    connect(&poll, &QTimer::timeout, [&] {
      auto* d = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
      if (!d || !d->isVisible()) return;
      poll.stop();
      openedIn = d->directory().absolutePath();
      auto* name = d->findChild<QLineEdit*>("fileNameEdit");  // the designer types the path, Enter
      if (!name) return;
      name->setText(mesh);
      QTest::keyClick(name, Qt::Key_Return);
    });
    poll.start();
    QTest::keyClick(&w, Qt::Key_I, Qt::ControlModifier);
    poll.stop();
    QCOMPARE(openedIn, QDir(dir.path()).absolutePath());
    QCOMPARE(QSettings().value("paths/lastDirectory").toString(), QFileInfo(mesh).absolutePath());
    QVERIFY(w.document().mesh().vertexCount() > 0);

    // Open Recent: one entry per file however it was named, with where it is.
    QString error;
    QVERIFY(w.openPath(dir.filePath("meshes/../meshes/ico.obj"), &error));
    QVERIFY(w.openPath(mesh, &error));
    QMenu* recent = nullptr;
    for (QMenu* m : w.findChildren<QMenu*>())
      if (m->title() == "Open &Recent") recent = m;
    QVERIFY(recent);
    QCOMPARE(recent->actions().size(), 1);
    QVERIFY2(recent->actions()[0]->text().contains("ico.obj") &&
                 recent->actions()[0]->text().contains(QDir::toNativeSeparators(QFileInfo(mesh).absolutePath())),
             qPrintable(recent->actions()[0]->text()));

    // The curve colours are explained over the view once there are curves.
    auto* legend = w.view().findChild<QLabel*>("curveLegend");
    QVERIFY(legend && !legend->isVisible());
    QVERIFY(w.openPath(sample("bunny-network.cwk"), &error));
    QVERIFY(legend->isVisible());
    // The opened project is framed whole: the bunny's centre is in view, not the old camera's.
    const auto surface = w.document().surface();
    const QPoint centre = w.view().project(surface->closestPoint(Eigen::Vector3d::Zero()).position);
    QVERIFY(w.view().rect().contains(centre));
    QVERIFY2((w.view().camera().position - w.view().focalPoint()).norm() > surface->scale(),
             "the camera is still as close as it was on the small sphere");
    for (const char* name : {"curve", "selected", "moving", "locked"}) QVERIFY2(legend->text().contains(name), name);
    saveShot(cw::views::grabWidget(w), "main_window_legend.png");

    // On the screen itself (the X server's pixels, not a rendering of the widgets): the view's
    // native GL window shows its frame, and the legend stays above it.
    QTest::qWait(500);  // the full-detail frame after the open
    const QImage frame = w.view().grabView().convertToFormat(QImage::Format_RGB32);
    QTest::qWait(150);
    QImage screen = cw::test::onScreen(w.view());
    saveShot(screen, "main_window_view_on_screen.png");
    const QRect legendRect(legend->mapTo(&w.view(), QPoint(0, 0)), legend->size());
    const QColor legendBackground = screen.pixelColor(legendRect.left() + 2, legendRect.center().y());
    QVERIFY2(std::abs(legendBackground.red() - 236) + std::abs(legendBackground.blue() - 241) < 12,
             qPrintable(legendBackground.name()));
    QImage scaledFrame = frame.scaled(screen.size());
    for (QImage* image : {&screen, &scaledFrame}) {
      QPainter blank(image);
      blank.fillRect(legendRect, Qt::black);
    }
    QVERIFY2(differingShare(screen, scaledFrame) < 0.02, qPrintable(QString::number(differingShare(screen, scaledFrame))));
    w.document().undoStack()->clear();
    w.document().newDocument();
  }

  void screenshotActionWritesAPng() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QString error;
    QVERIFY(w.openPath(sample("torus.obj"), &error));
    QTemporaryDir dir;
    const QString png = dir.filePath("shot.png");
    QVERIFY2(w.saveScreenshot(png, &error), qPrintable(error));
    QImage back(png);
    QVERIFY(!back.isNull());
    QCOMPARE(back.size(), w.view().grabView().size());
    w.document().newDocument();
  }

  void undoShortcutRevertsTheImportAndTitleShowsTheModifiedMark() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));  // shortcuts reach only the active window
    QVERIFY(!w.isWindowModified());
    QString error;
    QVERIFY(w.openPath(sample("icosphere.obj"), &error));
    QVERIFY(w.isWindowModified());
    QVERIFY(w.windowTitle().startsWith("Untitled"));
    QCOMPARE(w.document().mesh().vertexCount(), 162);
    // A click in the 3D view takes the keyboard from any text field (where Ctrl+Z undoes typing).
    QTest::mouseClick(&w.view(), Qt::LeftButton, {}, w.view().rect().center());
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(w.document().mesh().empty());
    QVERIFY(!w.isWindowModified());
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(w.document().mesh().vertexCount(), 162);

    QTemporaryDir dir;
    QVERIFY(w.savePath(dir.filePath("ico.cwk"), &error));
    QVERIFY(!w.isWindowModified());
    QVERIFY(w.windowTitle().startsWith("ico.cwk"));
  }

  void badFileShowsTheReasonAndKeepsTheDocument() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QString error;
    QVERIFY(w.openPath(sample("bunny.obj"), &error));
    QVERIFY(!w.openPath(QStringLiteral(CURVEWORK_TEST_DATA_DIR "/bad_meshes/nonmanifold_vertex.obj"), &error));
    QVERIFY2(error.contains("non-manifold vertex"), qPrintable(error));
    QCOMPARE(w.document().mesh().vertexCount(), 1839);
    QCOMPARE(w.document().undoStack()->count(), 1);
    w.document().newDocument();
  }

  void aDefectiveMeshIsOfferedARepairThatSaysWhatItChanged() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QString bad = QStringLiteral(CURVEWORK_TEST_DATA_DIR "/bad_meshes/nonmanifold_vertex.obj");
    // Declined: nothing changes.
    QString offered;
    QTimer::singleShot(200, [&offered] {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        offered = box->informativeText();
        box->reject();
      }
    });
    QVERIFY(!w.importMeshInteractively(bad));
    QVERIFY2(offered.contains("1 vertices split where surface sheets met"), qPrintable(offered));
    QCOMPARE(w.document().undoStack()->count(), 0);
    // Accepted: imported repaired, and the undo entry and the status bar say how.
    answerNextMessageBox("Repair and Import");
    QVERIFY(w.importMeshInteractively(bad));
    QCOMPARE(w.document().mesh().vertexCount(), 6);
    QCOMPARE(w.document().undoStack()->text(0),
             QString("Import Mesh nonmanifold_vertex.obj (repaired: 1 vertices split where surface sheets met)"));
    QVERIFY(w.statusBar()->currentMessage().contains("repaired: 1 vertices split"));
    // What no repair can fix is only refused.
    answerNextMessageBox("OK");
    QVERIFY(!w.importMeshInteractively(QStringLiteral(CURVEWORK_TEST_DATA_DIR "/bad_meshes/out_of_range_index.obj")));
    QCOMPARE(w.document().undoStack()->count(), 1);
  }

  void closingWithUnsavedChangesAsksFirst() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QString error;
    QVERIFY(w.openPath(sample("disk.obj"), &error));
    answerNextMessageBox("Cancel");
    QVERIFY(!w.close());  // the user cancelled: the window stays
    QVERIFY(w.isVisible());
    answerNextMessageBox("Discard");
    QVERIFY(w.close());
  }

  void inspectModeReportsAPickedPointOnCtrlClick() {
    cw::app::MainWindow w(recovery_.path());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QString error;
    QVERIFY(w.openPath(sample("bunny.obj"), &error));
    QTest::qWait(50);
    auto* inspect = dynamic_cast<cw::plugins::InspectMode*>(w.modes().active());
    QVERIFY(inspect);
    QTest::mouseClick(&w.view(), Qt::LeftButton, Qt::ControlModifier, w.view().rect().center());
    QVERIFY(inspect->lastPick().has_value());
    QVERIFY(w.statusBar()->currentMessage().startsWith("Point ("));
    // The picked point lies within the bunny's bounding box.
    const auto& m = w.document().mesh().vertices;
    for (int k = 0; k < 3; ++k) {
      QVERIFY((*inspect->lastPick())[k] >= m.col(k).minCoeff() - 1e-6);
      QVERIFY((*inspect->lastPick())[k] <= m.col(k).maxCoeff() + 1e-6);
    }
    w.document().newDocument();
  }

  void afterACrashTheNextStartOffersToRestore() {
    QTemporaryDir folder;
    {
      cw::app::MainWindow w(folder.path());
      QString error;
      QVERIFY(w.openPath(sample("torus.obj"), &error));
      QVERIFY(w.autosave().saveNow());
      // Simulated crash: the window goes away without the clean-exit path.
      w.document().newDocument();
    }
    cw::app::MainWindow next(folder.path());
    next.show();
    QVERIFY(next.autosave().recoveryAvailable());
    answerNextMessageBox("Restore");
    next.offerRecovery();
    QCOMPARE(next.document().project().meshSource, std::string("torus.obj"));
    QCOMPARE(next.document().mesh().vertexCount(), 24 * 12);
    QVERIFY(next.isWindowModified());
    QTest::qWait(50);  // let the docks lay out the new summary before the picture
    saveShot(cw::views::grabWidget(next), "restored_torus.png");
    answerNextMessageBox("Discard");
    QVERIFY(next.close());  // clean exit removes the recovery file
    QVERIFY(!next.autosave().recoveryAvailable());
  }
};

int main(int argc, char** argv) {
  cw::views::SurfaceView::useVtkSurfaceFormat();
  QApplication app(argc, argv);
  MainWindowTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "main_window_test.moc"
