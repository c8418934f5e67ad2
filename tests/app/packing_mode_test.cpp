// The Deformable Packing scenario as a designer does it, with real mouse events and the panel's
// buttons: paint a stroke of sizes, undo it, paint again, seed a mix of library curves, grow 50
// iterations, pause, delete a curve, resume, finish, connect the touching curves, save, reopen.
#include "app/gui/main_window.h"
#include "commands/document.h"
#include "core/solver/network_queries.h"
#include "core/surface/limit_surface.h"
#include "core/util/closest_segments.h"
#include "plugins/manual/manual_mode.h"
#include "plugins/packing/packing_mode.h"
#include "views/surface_view.h"
#include "tests/app/gui_test_support.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QLabel>
#include <QListWidget>
#include <QMouseEvent>
#include <QPushButton>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>

using cw::plugins::PackingMode;

using cw::test::child;
using cw::test::waitFor;

namespace {

void shot(cw::app::MainWindow& w, const QString& name) {
  QDir().mkpath(CURVEWORK_SCREENSHOT_DIR);
  QTest::qWait(30);
  cw::views::grabWidget(w).save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/") + name);
}

void stroke(QWidget* view, const QPoint& from, const QPoint& to, int steps = 10) {
  QTest::mousePress(view, Qt::LeftButton, {}, from);
  for (int i = 1; i <= steps; ++i) {
    const QPoint p = from + (to - from) * i / steps;
    QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(view, &move);
    QTest::qWait(10);
  }
  QTest::mouseRelease(view, Qt::LeftButton, {}, to);
}

/** The smallest distance between edges of different curves, independently of the solver. */
double closestCurves(const cw::core::LimitSurface& surface, const cw::core::Network& net) {
  const cw::core::LimitSurfaceEmbedding e(surface);
  std::vector<std::vector<Eigen::Vector3d>> x;
  for (const auto& c : net.curves()) x.push_back(cw::core::curvePositions(e, c));
  double best = INFINITY;
  for (std::size_t a = 0; a < x.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      for (std::size_t i = 0; i < x[a].size(); ++i)
        for (std::size_t j = 0; j < x[b].size(); ++j) {
          const auto &p0 = x[a][i], &p1 = x[a][(i + 1) % x[a].size()], &q0 = x[b][j], &q1 = x[b][(j + 1) % x[b].size()];
          if ((p0 - q0).norm() > best + (p1 - p0).norm() + (q1 - q0).norm()) continue;
          double s = 0, t = 0;
          cw::core::closestSegmentParameters(p0, p1, q0, q1, s, t);
          best = std::min(best, ((p0 + s * (p1 - p0)) - (q0 + t * (q1 - q0))).norm());
        }
  return best;
}

}  // namespace

class PackingModeTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("CurveworkTest");
  }

  void fillSmoothAndDensity() {
    cw::app::MainWindow w(dir_.path());
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QString error;
    QVERIFY2(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj"), &error), qPrintable(error));
    cw::commands::Document& doc = w.document();
    QVERIFY(w.activateMode("packing"));
    auto* mode = dynamic_cast<PackingMode*>(w.modes().active());
    const int start = doc.undoStack()->index();
    // Fill: one size everywhere, one undo step.
    mode->setBrushValue(0.3);
    QTest::mouseClick(child<QPushButton>(w, "packingFill"), Qt::LeftButton);
    QCOMPARE(doc.undoStack()->index(), start + 1);
    QCOMPARE(int(doc.sizing().size()), doc.mesh().vertexCount());
    for (double v : doc.sizing()) QCOMPARE(v, 0.3);
    // A large dab, then the Smooth brush over it: the spread of sizes narrows.
    QWidget* view = &w.view();
    const QPoint c = view->rect().center();
    mode->setBrush(PackingMode::Brush::Paint);
    mode->setBrushRadius(0.4);
    mode->setBrushValue(0.6);
    stroke(view, c, c + QPoint(5, 0), 2);
    auto spread = [&] {
      const auto [lo, hi] = std::minmax_element(doc.sizing().begin(), doc.sizing().end());
      return *hi - *lo;
    };
    const double painted = spread();
    QVERIFY2(painted > 0.2, qPrintable(QString::number(painted)));
    mode->setBrush(PackingMode::Brush::Smooth);
    mode->setBrushRadius(1.0);
    for (int i = 0; i < 4; ++i) stroke(view, c + QPoint(-30, 0), c + QPoint(30, 0), 4);
    QVERIFY2(spread() < 0.8 * painted, qPrintable(QString::number(spread() / painted)));
    QCOMPARE(doc.undoStack()->index(), start + 6);
    QCOMPARE(doc.undoStack()->undoText(), QString("Smooth sizes"));
    // Half as many curves as fit at these sizes.
    PackingMode::Settings s = mode->settings();
    s.density = 0.5;
    mode->setSettings(s);
    mode->seed();
    QVERIFY(waitFor([&] { return doc.network().curveCount() > 0; }, 30000));
    const int half = doc.network().curveCount();
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(doc.network().curveCount(), 0);
    s.density = 1.0;
    mode->setSettings(s);
    mode->seed();
    QVERIFY(waitFor([&] { return doc.network().curveCount() > 0; }, 30000));
    QVERIFY2(std::abs(doc.network().curveCount() - 2 * half) <= 1,
             qPrintable(QString("%1 and %2").arg(half).arg(doc.network().curveCount())));
    shot(w, "packing_0_full.png");
  }

  void paintSeedGrowPauseEditResumeConnectSaveReopen() {
    cw::app::MainWindow w(dir_.path());
    w.resize(1400, 950);
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QString error;
    QVERIFY2(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/bunny.obj"), &error), qPrintable(error));
    cw::commands::Document& doc = w.document();
    doc.addPresetCurve("Circle");
    doc.addPresetCurve("Heart");
    QVERIFY(w.activateMode("packing"));
    auto* mode = dynamic_cast<PackingMode*>(w.modes().active());
    QVERIFY(mode);
    QWidget* view = &w.view();
    QTest::qWait(100);
    const QPoint c = view->rect().center();
    const double uniform = mode->uniformSize();
    QVERIFY(uniform > 0);

    // A stroke of large sizes, then undone: the field is gone again, the view plain.
    const int start = doc.undoStack()->index();
    QTest::mouseClick(child<QWidget>(w, "packingBrushPaint"), Qt::LeftButton);
    QCOMPARE(mode->brush(), PackingMode::Brush::Paint);
    mode->setBrushRadius(0.25 * doc.surface()->scale());
    mode->setBrushValue(1.6 * uniform);
    stroke(view, c + QPoint(-120, 0), c + QPoint(120, 0));
    QCOMPARE(doc.undoStack()->index(), start + 1);
    QCOMPARE(int(doc.sizing().size()), doc.mesh().vertexCount());
    QVERIFY(*std::max_element(doc.sizing().begin(), doc.sizing().end()) > 1.3 * uniform);
    QVERIFY(w.view().surfaceFieldVisible());
    shot(w, "packing_1_stroke.png");
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(doc.undoStack()->index(), start);
    QVERIFY(doc.sizing().empty());
    QVERIFY(!w.view().surfaceFieldVisible());

    // Painted again: large across the middle, small at the top; the rest keeps the one size.
    stroke(view, c + QPoint(-150, 40), c + QPoint(150, 40));
    mode->setBrushValue(0.7 * uniform);
    mode->setBrushRadius(0.1 * doc.surface()->scale());
    stroke(view, c + QPoint(-240, -60), c + QPoint(-160, -60));  // the head
    QCOMPARE(doc.undoStack()->index(), start + 2);
    const auto [lo, hi] = std::minmax_element(doc.sizing().begin(), doc.sizing().end());
    QVERIFY2(*hi / *lo > 1.8, qPrintable(QString::number(*hi / *lo)));
    shot(w, "packing_2_painted.png");

    // A mix of hearts and circles, 3:1, from the panel's list; seeded on the worker.
    auto* mix = child<QListWidget>(w, "packingMix");
    QVERIFY(mix);
    for (int i = 0; i < mix->count(); ++i) {
      const QString name = mix->item(i)->text();
      if (name == "Heart" || name == "Circle") mix->item(i)->setCheckState(Qt::Checked);
    }
    mix->setCurrentRow(int(std::find_if(doc.library().curves.begin(), doc.library().curves.end(),
                                        [](const auto& k) { return k.name == "Heart"; }) -
                           doc.library().curves.begin()));
    child<QDoubleSpinBox>(w, "packingWeight")->setValue(3.0);
    PackingMode::Settings s = mode->settings();
    QCOMPARE(int(s.mix.size()), 2);
    s.count = 24;
    s.maxIterations = 400;
    s.until = 2e-3;
    mode->setSettings(s);
    // A seeding cancelled at once changes nothing.
    QTest::mouseClick(child<QPushButton>(w, "packingSeedButton"), Qt::LeftButton);
    QVERIFY(mode->seeding());
    QCOMPARE(child<QPushButton>(w, "packingPause")->text(), QString("Cancel"));
    QTest::mouseClick(child<QPushButton>(w, "packingPause"), Qt::LeftButton);
    QVERIFY(!mode->seeding());
    QTest::qWait(3000);  // the worker finishes unseen
    QCOMPARE(doc.network().curveCount(), 0);
    QCOMPARE(doc.undoStack()->index(), start + 2);
    QTest::mouseClick(child<QPushButton>(w, "packingSeedButton"), Qt::LeftButton);
    bool sawProgress = false;  // the panel tells how far the darts are
    QVERIFY(waitFor([&] {
      sawProgress = sawProgress || child<QLabel>(w, "packingProgress")->text().contains(QRegularExpression("Seeding… \\d+%"));
      return doc.network().curveCount() == 24;
    }, 30000));
    QVERIFY(sawProgress);
    QCOMPARE(doc.undoStack()->index(), start + 3);
    int hearts = 0;
    for (const auto& curve : doc.network().curves()) hearts += curve.rest.vertexCount() != doc.library().curves[0].sampleCount;
    shot(w, "packing_3_seeded.png");

    // Grow 50 iterations and pause: one undo step, nothing crossed.
    const cw::core::Network seeded = doc.network();
    QTest::mouseClick(child<QPushButton>(w, "packingGrow"), Qt::LeftButton);
    QVERIFY(mode->growing());
    QVERIFY(waitFor([&] { return child<QLabel>(w, "packingProgress")->text().contains(QRegularExpression("Iteration ([5-9]\\d|\\d{3,})")); }, 60000));
    QTest::mouseClick(child<QPushButton>(w, "packingPause"), Qt::LeftButton);
    QVERIFY(!mode->growing());
    QCOMPARE(doc.undoStack()->index(), start + 4);
    QVERIFY(!(doc.network() == seeded));
    const double dMin = doc.network().parameters().dMin();
    QVERIFY(closestCurves(*doc.surface(), doc.network()) >= dMin);
    shot(w, "packing_4_paused.png");

    // While paused, the manual tools: delete a curve.
    QVERIFY(w.activateMode("manual"));
    auto* manual = dynamic_cast<cw::plugins::ManualMode*>(w.modes().active());
    manual->select(5);
    manual->deleteSelected();
    QCOMPARE(doc.network().curveCount(), 23);
    QVERIFY(w.activateMode("packing"));

    // Resume to the stop criterion, then connect the curves that touch.
    const double coverageBefore = mode->coverage();
    QCOMPARE(child<QPushButton>(w, "packingGrow")->text(), QString("Resume"));
    QTest::mouseClick(child<QPushButton>(w, "packingGrow"), Qt::LeftButton);
    QVERIFY(waitFor([&] { return !mode->growing(); }, 120000));
    QVERIFY(mode->coverage() > coverageBefore);
    QVERIFY(closestCurves(*doc.surface(), doc.network()) >= dMin);
    shot(w, "packing_5_finished.png");
    const int touching = mode->touchingPairs();
    QVERIFY(touching > 0);
    QTest::mouseClick(child<QPushButton>(w, "packingConnect"), Qt::LeftButton);
    QCOMPARE(int(doc.network().connections().size()), touching);
    shot(w, "packing_6_connected.png");

    // Saved and reopened: the same network and sizes.
    const QString path = dir_.filePath("packed.cwk");
    QVERIFY2(w.savePath(path, &error), qPrintable(error));
    const cw::core::Network saved = doc.network();
    const std::vector<double> sizes = doc.sizing();
    QVERIFY2(w.openPath(path, &error), qPrintable(error));
    QVERIFY(doc.network() == saved);
    QVERIFY(doc.sizing() == sizes);
    Q_UNUSED(hearts);
  }
};

QTEST_MAIN(PackingModeTest)
#include "packing_mode_test.moc"
