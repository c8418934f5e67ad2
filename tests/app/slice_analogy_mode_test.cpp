// The Slice Analogies mode and the library's analogy tool as a designer uses them, under Xvfb
// with real mouse events: the bunny sliced by two orthogonal families in a painted region,
// the spike pair previewed and applied, undone, then the smoothing pair applied; a library
// curve styled through the Analogy dialog. Screenshots go to test-screenshots.
#include "app/gui/main_window.h"
#include "commands/document.h"
#include "core/analogy/library_analogy.h"
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_validation.h"
#include "plugins/slicing/slice_analogy_mode.h"
#include "views/surface_view.h"
#include "tests/app/gui_test_support.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QMenu>
#include <QMouseEvent>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QToolButton>

using cw::plugins::SliceAnalogyMode;

using cw::test::child;
using cw::test::waitFor;

namespace {

/** A brush stroke through the screen positions of world points. */
void stroke(cw::views::SurfaceView& view, const std::vector<Eigen::Vector3d>& world) {
  QTest::mousePress(&view, Qt::LeftButton, {}, view.project(world.front()));
  for (std::size_t i = 1; i < world.size(); ++i) {
    const QPoint p = view.project(world[i]);
    QMouseEvent e(QEvent::MouseMove, p, view.mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &e);
    QTest::qWait(5);
  }
  QTest::mouseRelease(&view, Qt::LeftButton, {}, view.project(world.back()));
}

/** The view shows the document's surface (a new one is tessellated on a worker first). */
bool surfaceShown(cw::app::MainWindow& w) {
  return w.view().shows(w.document().surface().get(), w.document().project().parameters.displaySubdivisionLevel);
}

void chooseExample(cw::app::MainWindow& w, const char* name) {
  auto* add = child<QToolButton>(w, "sliceAddExample");
  QAction* a = add->menu()->findChild<QAction*>(QString("example:") + name);
  QVERIFY(a);
  a->trigger();
}

}  // namespace

class SliceAnalogyModeTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("CurveworkTest");
  }

  void spikesInAPaintedRegionThenUndoThenSmoothing();
  void theLibraryAnalogyToolMakesANewCurve();
};

void SliceAnalogyModeTest::spikesInAPaintedRegionThenUndoThenSmoothing() {
  cw::app::MainWindow w(dir_.path());
  w.resize(1400, 900);
  w.show();
  w.activateWindow();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  QString error;
  QVERIFY2(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/bunny.obj"), &error), qPrintable(error));
  cw::commands::Document& doc = w.document();
  QVERIFY(waitFor([&] { return doc.mesh().vertexCount() == 1839; }, 20000));
  const cw::core::ControlMesh original = doc.mesh();
  QVERIFY(w.activateMode("slicing"));
  auto* mode = dynamic_cast<SliceAnalogyMode*>(w.modes().active());
  QVERIFY(mode);
  cw::views::SurfaceView& view = w.view();
  view.setCamera({{0, 5, 40}, {0, 5, 0}, {0, 1, 0}, 30.0});  // the bunny from the front of its side
  QTest::qWait(100);
  // Two orthogonal families of parallel planes, refined once, from the panel.
  child<QComboBox>(w, "sliceFamily1Axis")->setCurrentIndex(0);
  child<QSpinBox>(w, "sliceFamily1Count")->setValue(30);
  child<QCheckBox>(w, "sliceFamily2")->setChecked(true);
  child<QComboBox>(w, "sliceFamily2Axis")->setCurrentIndex(1);
  child<QSpinBox>(w, "sliceFamily2Count")->setValue(30);
  child<QSpinBox>(w, "sliceLevel")->setValue(2);
  QCOMPARE(mode->options().families.size(), std::size_t(2));
  // Paint the region over the back and head: the control vertices nearest the viewer up there.
  QTest::mouseClick(child<QToolButton>(w, "slicePaint"), Qt::LeftButton);
  child<QDoubleSpinBox>(w, "sliceBrushRadius")->setValue(2.5);
  std::vector<Eigen::Vector3d> path;
  for (int k = 0; k <= 30; ++k) path.emplace_back(-3.0 + 4.0 * k / 30, 4.0 + 2.5 * k / 30, 10.0);
  for (Eigen::Vector3d& p : path) p = doc.surface()->closestPoint(p).position;
  const int stepsBefore = doc.undoStack()->count();
  stroke(view, path);
  const auto inside = std::count(mode->region().begin(), mode->region().end(), 1);
  QVERIFY2(inside > 100 && inside < 1500, qPrintable(QString::number(inside)));
  QCOMPARE(doc.undoStack()->count(), stepsBefore);  // painting a region is a selection, not an edit
  QTest::mouseClick(child<QToolButton>(w, "slicePaint"), Qt::LeftButton);  // the brush off again
  // The spike pair, previewed: the slices before and after are drawn, the surface is as it was.
  chooseExample(w, "Spikes");
  QCOMPARE(child<QComboBox>(w, "sliceExampleA")->currentText(), QString("Spikes A"));
  child<QDoubleSpinBox>(w, "sliceExampleLength")->setValue(8.0);
  QTest::mouseClick(child<QPushButton>(w, "slicePreview"), Qt::LeftButton);
  QVERIFY(waitFor([&] { return mode->hasPreview(); }, 60000));
  QVERIFY(view.sliceCurvesShown() > 10);
  cw::test::saveShot(*mode->panel(), "slice-0-panel.png");
  QCOMPARE(doc.mesh(), original);
  cw::test::saveShot(w, "slice-1-preview.png");
  // A changed setting makes the preview stale: it goes, and comes back for the same settings.
  child<QSpinBox>(w, "sliceFamily1Count")->setValue(31);
  QVERIFY(!mode->hasPreview());
  QCOMPARE(view.sliceCurvesShown(), 0);
  child<QSpinBox>(w, "sliceFamily1Count")->setValue(30);
  QTest::mouseClick(child<QPushButton>(w, "slicePreview"), Qt::LeftButton);
  QVERIFY(waitFor([&] { return mode->hasPreview(); }, 60000));
  // Apply: one undo step; the refined mesh moved only in the region.
  const int steps = doc.undoStack()->count();
  QTest::mouseClick(child<QPushButton>(w, "sliceApply"), Qt::LeftButton);
  QVERIFY(waitFor([&] { return doc.mesh().vertexCount() != 1839; }, 60000));
  QCOMPARE(doc.undoStack()->count(), steps + 1);
  QCOMPARE(doc.undoStack()->undoText(), QString("Slice Analogy"));
  QCOMPARE(view.sliceCurvesShown(), 0);
  cw::core::validateControlMesh(doc.mesh());
  QVERIFY(waitFor([&] { return surfaceShown(w); }, 60000));  // built on a worker
  cw::test::saveShot(w, "slice-2-spikes-applied.png");
  // Undo gives the bunny back, and the region painted on it.
  doc.undoStack()->undo();
  QCOMPARE(doc.mesh(), original);
  QCOMPARE(std::count(mode->region().begin(), mode->region().end(), 1), inside);
  // The smoothing pair, applied straight away (Apply previews first).
  chooseExample(w, "Smoothing");
  QCOMPARE(child<QComboBox>(w, "sliceExampleAPrime")->currentText(), QString("Smoothing A'"));
  child<QDoubleSpinBox>(w, "sliceExampleLength")->setValue(0);  // Auto
  QTest::mouseClick(child<QPushButton>(w, "sliceApply"), Qt::LeftButton);
  QVERIFY(waitFor([&] { return doc.mesh().vertexCount() != 1839; }, 60000));
  QCOMPARE(doc.undoStack()->undoText(), QString("Slice Analogy"));
  QVERIFY(waitFor([&] { return surfaceShown(w); }, 60000));
  cw::test::saveShot(w, "slice-3-smoothing-applied.png");
}

void SliceAnalogyModeTest::theLibraryAnalogyToolMakesANewCurve() {
  cw::app::MainWindow w(dir_.path());
  w.resize(1400, 900);
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  cw::commands::Document& doc = w.document();
  doc.newDocument();
  // The shipped smoothing pair from the Add menu, then the target: a wavy line of the pair's waves.
  auto* add = child<QToolButton>(w, "curveAdd");
  add->menu()->findChild<QAction*>("analogyExample:Smoothing")->trigger();
  QCOMPARE(doc.library().size(), 2);
  auto [a, aPrime] = cw::core::makeAnalogyExample("Smoothing");
  cw::core::LibraryCurve target = a;
  target.name = "Ripple";
  for (Eigen::Vector2d& p : target.controlPoints) p.y() = 0.3 * std::sin(0.8 * p.x()) + 0.8 * p.y();
  doc.addLibraryCurve(target);
  const int steps = doc.undoStack()->count();
  QTimer::singleShot(200, [&] {
    auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget());
    QVERIFY(dialog);
    QCOMPARE(child<QComboBox>(*dialog, "analogyA")->currentText(), QString("Smoothing A"));
    QCOMPARE(child<QComboBox>(*dialog, "analogyAPrime")->currentText(), QString("Smoothing A'"));
    child<QComboBox>(*dialog, "analogyB")->setCurrentIndex(2);
    cw::test::saveShot(*dialog, "slice-4-analogy-dialog.png");
    dialog->accept();
  });
  QTest::mouseClick(child<QToolButton>(w, "curveAnalogy"), Qt::LeftButton);
  QVERIFY(waitFor([&] { return doc.library().size() == 4; }, 5000));
  QCOMPARE(doc.undoStack()->count(), steps + 1);
  const cw::core::LibraryCurve& made = doc.library().curves[3];
  QCOMPARE(QString::fromStdString(made.name), QString("Ripple analogy"));
  const double before = cw::core::turningEnergy(cw::core::analogyTarget(target));
  const double after = cw::core::turningEnergy(cw::core::analogyTarget(made));
  qInfo("turning energy of the ripple %.4g, of its analogy %.4g", before, after);
  QVERIFY(after < 0.5 * before);
  cw::test::saveShot(w, "slice-5-library-analogy.png");
  doc.undoStack()->undo();
  QCOMPARE(doc.library().size(), 3);
}

QTEST_MAIN(SliceAnalogyModeTest)
#include "slice_analogy_mode_test.moc"
