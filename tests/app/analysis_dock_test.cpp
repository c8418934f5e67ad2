// The Analysis dock as a designer uses it: two connected circles on the icosphere, Run in the
// background, the spectrum and weak spots compared with a direct core call; Cancel stops a run.
#include "app/gui/analysis_wiring.h"
#include "app/gui/main_window.h"
#include "commands/document.h"
#include "core/analysis/network_to_rods.h"
#include "core/analysis/rod_energy.h"
#include "core/analysis/stability_analysis.h"
#include "core/solver/embedding_surface.h"
#include "core/surface/geodesic_distance.h"
#include "core/surface/limit_surface.h"
#include "plugins/layout_mode.h"
#include "views/analysis_comparison.h"
#include "views/analysis_panel.h"
#include "views/plot_widget.h"
#include "views/surface_view.h"
#include "tests/app/gui_test_support.h"

#include <QApplication>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

using namespace cw;

namespace {

using test::differingPixels;
using test::saveShot;
using test::twoCircles;

}  // namespace

class AnalysisDockTest : public QObject {
  Q_OBJECT
  QTemporaryDir recovery_;

  struct Setup {
    app::MainWindow* w;
    views::AnalysisPanel* panel;
    app::AnalysisWiring* wiring;
  };

  Setup open(app::MainWindow& w) {
    w.resize(1600, 1000);
    w.show();
    QString error;
    if (!w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj"), &error))
      qFatal("open: %s", qPrintable(error));
    w.document().setNetworkLive(twoCircles(*w.document().surface()));
    return {&w, w.findChild<views::AnalysisPanel*>("analysisPanel"), w.findChild<app::AnalysisWiring*>()};
  }

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("CurveworkTest");
  }

  void runMatchesCore() {
    app::MainWindow w(recovery_.path());
    const Setup s = open(w);
    QVERIFY(s.panel && s.wiring);
    views::AnalysisSettings settings = s.panel->settings();
    // Defaults come from the document: 5% of the printed size, its rod radius in mm.
    const core::ProjectParameters& params = w.document().project().parameters;
    const double mmPerUnit = params.modelSizeMm / w.document().surface()->scale();
    QCOMPARE(settings.searchRadiusMm, 0.05 * params.modelSizeMm);
    QVERIFY(std::abs(settings.rodRadiusMm - params.rodRadius * mmPerUnit) < 1e-3);
    settings.modeCount = 8;
    settings.searchRadiusMm = 15.0;
    s.panel->setSettings(settings);
    settings = s.panel->settings();  // what the spin boxes hold (rounded to their decimals)

    QTest::qWait(50);
    const QImage before = w.view().grabView();
    QVERIFY(!w.view().virtualEdgesVisible());
    QSignalSpy ended(s.wiring, &app::AnalysisWiring::runEnded);
    QTest::mouseClick(s.panel->runButton(), Qt::LeftButton);
    QVERIFY(s.panel->running());
    QVERIFY(ended.wait(120000));
    QVERIFY2(s.wiring->outcome(), qPrintable(s.panel->statusLabel()->text()));
    QCOMPARE(s.panel->progressBar()->value(), 1000);
    // The keys go back to the view, not to the panel's next field (it ate Ctrl+Shift+P).
    QCOMPARE(w.focusWidget(), static_cast<QWidget*>(&w.view()));

    // The same analysis called directly on the core.
    const auto surface = w.document().surface();
    core::LimitSurfaceEmbedding embedding(*surface);
    core::NetworkRodOptions no;
    no.millimetresPerUnit = mmPerUnit;
    no.material.youngsModulus = settings.youngsModulusMpa;
    no.material.poissonRatio = settings.poissonRatio;
    no.material.density = settings.densityGPerCm3 * core::kTonnesPerMm3PerGPerCm3;
    no.rodRadius = settings.rodRadiusMm;
    const core::NetworkRods rods = core::networkToRods(w.document().network(), embedding, no);
    const core::GeodesicDistance heat(*surface, 2);
    core::StabilityOptions o;
    o.modal.modeCount = settings.modeCount;
    o.virtualEdges.radius = settings.searchRadiusMm;
    const auto direct = core::analyzeStability(rods.input, o, core::surfaceGeodesics(rods, heat));
    QVERIFY(direct);

    const auto& plotted = s.panel->spectrumPlot()->series();
    QVERIFY(!plotted.empty());  // the eigenvalues first (then an invisible range pad)
    QCOMPARE(static_cast<int>(plotted[0].y.size()), static_cast<int>(direct->modal.eigenvalues.size()));
    QCOMPARE(static_cast<int>(plotted[0].y.size()), settings.modeCount);
    for (std::size_t i = 0; i < plotted[0].y.size(); ++i) {
      const double ref = direct->modal.eigenvalues[static_cast<Eigen::Index>(i)];
      QVERIFY2(std::abs(plotted[0].y[i] - ref) <= 1e-8 * std::abs(ref), qPrintable(QString::number(i)));
      QCOMPARE(plotted[0].x[i], double(i + 1));
    }
    const auto& spots = s.panel->result().weakSpots;
    QVERIFY(!direct->weakSpots.empty());
    QCOMPARE(spots.size(), direct->weakSpots.size());
    QCOMPARE(s.panel->weakSpotList()->count(), static_cast<int>(spots.size()));
    for (std::size_t i = 0; i < spots.size(); ++i) {
      QVERIFY(std::abs(spots[i].score - direct->weakSpots[i].score) <= 1e-8 * direct->weakSpots[i].score);
      QCOMPARE(spots[i].mode, direct->weakSpots[i].mode);
      QVERIFY((spots[i].location * mmPerUnit - direct->weakSpots[i].location).norm() < 1e-9);
      if (i > 0) QVERIFY(spots[i].score <= spots[i - 1].score);  // ranked
    }
    QVERIFY(s.panel->weakSpotList()->item(0)->text().contains(QString::number(spots[0].score, 'g', 4)));

    // The heatmap: virtual edges drawn over [0, 99th percentile] (one outlier must not leave
    // the web one blue), the peak named on the scalar bar, redrawn when the interval narrows.
    QVERIFY(w.view().virtualEdgesVisible());
    QCOMPARE(s.panel->colourMin(), 0.0);
    std::vector<double> sorted = direct->scores.edge;
    std::sort(sorted.begin(), sorted.end());
    const double p99 = sorted[static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size() - 1))];
    QVERIFY2(std::abs(s.panel->colourMax() - p99) <= 1e-4 * p99,
             qPrintable(QStringLiteral("%1 vs %2").arg(s.panel->colourMax()).arg(p99)));
    QVERIFY(p99 < direct->scores.peak);
    QVERIFY2(w.view().scalarBarTitle().contains(QString::number(direct->scores.peak, 'g', 4)),
             qPrintable(w.view().scalarBarTitle()));
    QTest::qWait(50);
    const QImage heatmap = w.view().grabView();
    heatmap.save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/analysis_heatmap.png"));
    QVERIFY2(differingPixels(before, heatmap) > 500, qPrintable(QString::number(differingPixels(before, heatmap))));
    s.panel->setColourRange(0.0, 0.2 * direct->scores.peak);
    emit s.panel->colourRangeChanged(s.panel->colourMin(), s.panel->colourMax());
    QTest::qWait(50);
    const QImage narrowed = w.view().grabView();
    narrowed.save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/analysis_heatmap_narrow.png"));
    QVERIFY(differingPixels(heatmap, narrowed) > 100);

    // Clicking a weak spot frames it: from outside, at the surface point nearest to it, with
    // enough around it to see where it is, and in view (the surface pick there finds it).
    w.view().rotateCamera(180, 0);  // the spot may now be behind the shape
    s.panel->weakSpotList()->setCurrentRow(0);
    const Eigen::Vector3d spot = surface->closestPoint(spots[0].location).position;
    QVERIFY((w.view().focalPoint() - spot).norm() < 1e-9);
    const double distance = (w.view().camera().position - spot).norm();
    QVERIFY2(distance > 0.2 * surface->scale(), qPrintable(QString::number(distance / surface->scale())));
    QTest::qWait(50);
    const QPoint at = w.view().project(spot);
    QVERIFY(w.view().rect().adjusted(20, 20, -20, -20).contains(at));
    Eigen::Vector3d picked;
    QVERIFY(w.view().pickSurface(at, &picked));
    QVERIFY2((picked - spot).norm() < 0.02 * surface->scale(), qPrintable(QString::number((picked - spot).norm())));
    w.view().grabView().save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/analysis_weak_spot_focus.png"));

    // The mode viewer animates the network along the core's mode, scaled to the amplitude.
    QVERIFY(!w.view().modeShapeVisible());
    s.panel->setShownMode(1);
    QVERIFY(w.view().modeShapeVisible());
    const auto u = core::nodeDisplacements(*direct->model, direct->modal.modes.col(0));
    const auto& shown = s.wiring->shownDisplacement();
    QCOMPARE(shown.size(), u.size());
    double largest = 0.0;
    for (const auto& x : u) largest = std::max(largest, x.norm());
    const double k = s.panel->modeAmplitudeMm() / largest;
    for (std::size_t i = 0; i < u.size(); ++i) QVERIFY((shown[i] - k * u[i]).norm() < 1e-6 * s.panel->modeAmplitudeMm());
    QTest::qWait(50);
    const QImage frame0 = w.view().grabView();
    frame0.save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/analysis_mode1.png"));
    const int frames = s.wiring->animationFrames();
    // The timer keeps it moving; how fast depends on the machine, so wait for frames, not time.
    QTRY_VERIFY_WITH_TIMEOUT(s.wiring->animationFrames() >= frames + 3, 20000);
    s.panel->setShownMode(0);
    QVERIFY(!w.view().modeShapeVisible());
    saveShot(w, "analysis_dock_result.png");
    saveShot(*s.panel, "analysis_panel_result.png");
  }

  void beforeAfterComparison() {
    app::MainWindow w(recovery_.path());
    const Setup s = open(w);
    views::AnalysisSettings settings = s.panel->settings();
    settings.modeCount = 6;
    settings.searchRadiusMm = 15.0;
    s.panel->setSettings(settings);
    QSignalSpy ended(s.wiring, &app::AnalysisWiring::runEnded);
    QVERIFY(!s.panel->keepButton()->isEnabled());
    QTest::mouseClick(s.panel->runButton(), Qt::LeftButton);
    QVERIFY(ended.wait(120000));
    QVERIFY(s.wiring->outcome());
    QVERIFY(s.panel->keepButton()->isEnabled());
    QVERIFY(!s.panel->compareButton()->isEnabled());
    QTest::mouseClick(s.panel->keepButton(), Qt::LeftButton);
    QVERIFY(s.wiring->snapshotA());
    QVERIFY(s.panel->compareButton()->isEnabled());
    const double peakA = s.wiring->snapshotA()->rows.peakScore;

    // The edit the analysis suggests: select the best weak spot between two curves, Connect.
    const auto& rows = s.wiring->outcome()->rows.weakSpots;
    int pick = -1;
    for (int i = 0; i < static_cast<int>(rows.size()) && pick < 0; ++i)
      if (rows[i].curveA != rows[i].curveB) pick = i;
    QVERIFY(pick >= 0);
    const views::AnalysisWeakSpotRow spot = rows[pick];  // a copy: Run replaces it
    const core::Connection suggested = s.wiring->outcome()->suggestedConnections[pick];
    QVERIFY(!s.panel->connectSpotButton()->isEnabled());  // nothing selected yet
    s.panel->weakSpotList()->setCurrentRow(pick);
    QVERIFY(s.panel->connectSpotButton()->isEnabled());
    const int undoBefore = w.document().undoStack()->count();
    const QString modeBefore = w.modes().active() ? w.modes().active()->id() : QString();
    auto* analysisDock = w.findChild<QDockWidget*>("analysisDock");
    const QRect dockBefore = analysisDock->geometry();
    QVERIFY(w.view().virtualEdgesVisible());
    QTest::mouseClick(s.panel->connectSpotButton(), Qt::LeftButton);
    QCOMPARE(w.document().network().connections().size(), std::size_t(2));
    QCOMPARE(w.document().network().connections()[1], suggested);
    QCOMPARE(w.document().undoStack()->count(), undoBefore + 1);
    QCOMPARE(w.document().undoStack()->undoText(), QStringLiteral("Connect Weak Spot"));
    // The designer stays where they were: same mode, the dock as it was; the old heatmap no
    // longer describes the network, so it goes until the next run.
    QCOMPARE(w.modes().active() ? w.modes().active()->id() : QString(), modeBefore);
    QCOMPARE(analysisDock->geometry(), dockBefore);
    QVERIFY(s.wiring->resultStale());
    QVERIFY(!w.view().virtualEdgesVisible());
    // The two sites were a search radius apart; the solver pulls them together.
    const auto surface = w.document().surface();
    auto gap = [&] {
      const core::Network& n = w.document().network();
      const core::Connection& c = n.connections()[1];
      auto at = [&](int curve, double t) {
        const core::RestShape& r = n.curve(curve).rest;
        const core::CurveLocation l = core::locateOnCurve(r, t);
        return ((1 - l.weight) * surface->position(n.curve(curve).points[r.edgeStart(l.edge)]) +
                l.weight * surface->position(n.curve(curve).points[r.edgeEnd(l.edge)])).eval();
      };
      return (at(c.curveA, c.tA) - at(c.curveB, c.tB)).norm();
    };
    // Closed as the solver tests require: within 1e-4 of the curve's length.
    const double length = w.document().network().curve(suggested.curveA).rest.length;
    QVERIFY(gap() > 1e-2 * length);
    QTRY_VERIFY_WITH_TIMEOUT(gap() < 1e-4 * length, 60000);
    w.settleMode();
    QTest::qWait(50);
    w.view().grabView().save(QStringLiteral(CURVEWORK_SCREENSHOT_DIR "/analysis_weak_spot_connected.png"));
    QTest::mouseClick(s.panel->runButton(), Qt::LeftButton);
    QVERIFY(ended.wait(120000));
    QCOMPARE(ended.count(), 2);
    QVERIFY(!s.wiring->resultStale() && w.view().virtualEdgesVisible());
    const double peakB = s.wiring->outcome()->rows.peakScore;
    QVERIFY2(peakB < peakA, qPrintable(QStringLiteral("%1 -> %2").arg(peakA).arg(peakB)));  // what the edit bought

    QTest::mouseClick(s.panel->compareButton(), Qt::LeftButton);
    views::AnalysisComparison* cmp = s.wiring->comparison();
    QVERIFY(cmp && cmp->isVisible());
    QVERIFY(cmp->viewA()->virtualEdgesVisible() && cmp->viewB()->virtualEdgesVisible());
    // Each side captioned with its own network, and drawing its tubes: a pick on a curve point
    // finds a curve in both views.
    QVERIFY(cmp->captionA()->text().contains("A (before)") && cmp->captionA()->text().contains("connections 1"));
    QVERIFY(cmp->captionB()->text().contains("B (after)") && cmp->captionB()->text().contains("connections 2"));
    QTest::qWait(50);
    const std::pair<views::SurfaceView*, const core::Network*> shown[2] = {
        {cmp->viewA(), s.wiring->snapshotA()->network.get()}, {cmp->viewB(), s.wiring->outcome()->network.get()}};
    for (const auto& [v, n] : shown) {
      const Eigen::Vector3d onCurve = surface->position(n->curve(0).points[12]);
      QVERIFY(v->pickCurve(v->project(onCurve), nullptr) == 0);
    }
    const QString summary = cmp->summaryLabel()->text();
    QVERIFY(summary.contains(QString::number(peakA, 'g', 4)) && summary.contains(QString::number(peakB, 'g', 4)));
    const auto& hist = cmp->histogramPlot()->series();
    QCOMPARE(hist.size(), std::size_t(2));
    const int counts[2] = {s.wiring->snapshotA()->rows.virtualEdgeCount, s.wiring->outcome()->rows.virtualEdgeCount};
    for (int k = 0; k < 2; ++k) {
      double total = 0;
      for (double y : hist[k].y) total += y;
      QCOMPARE(static_cast<int>(total), counts[k]);
    }
    // Linked cameras: turning A turns B.
    cmp->viewA()->rotateCamera(40, 15);
    QVERIFY((cmp->viewA()->camera().position - cmp->viewB()->camera().position).norm() < 1e-9);
    QVERIFY((cmp->viewA()->camera().viewUp - cmp->viewB()->camera().viewUp).norm() < 1e-9);
    cmp->viewB()->focusOn(spot.location, spot.radius * 2);
    QVERIFY((cmp->viewA()->focalPoint() - cmp->viewB()->focalPoint()).norm() < 1e-9);
    QVERIFY((cmp->viewA()->focalPoint() - surface->closestPoint(spot.location).position).norm() < 1e-9);
    // Counts over a log axis: the few high-scoring edges show beside the many low ones.
    QVERIFY(cmp->histogramPlot()->logY());
    cmp->viewA()->resetCamera();
    saveShot(*cmp, "analysis_before_after.png");
    // Closed from inside: Esc, or the Close button.
    cmp->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(cmp));
    QTest::keyClick(cmp->viewA(), Qt::Key_Escape);
    QVERIFY(!cmp->isVisible());
    QTest::mouseClick(s.panel->compareButton(), Qt::LeftButton);
    QVERIFY(cmp->isVisible());
    auto* close = cmp->findChild<QDialogButtonBox*>("comparisonButtons")->button(QDialogButtonBox::Close);
    QTest::mouseClick(close, Qt::LeftButton);
    QVERIFY(!cmp->isVisible());

    // One undo step takes the suggested connection (and the relaxation after it) back.
    w.settleMode();
    w.document().undoStack()->undo();
    QCOMPARE(w.document().network().connections().size(), std::size_t(1));
  }

  void convertContactsToConnections() {
    // Two circles that touch but are not connected: printed, they fuse there. The analysis
    // finds the contact, and Convert turns it into a connection the designer can see and edit.
    app::MainWindow w(recovery_.path());
    const Setup s = open(w);
    core::Network touching = w.document().network();
    touching.removeConnection(0);
    w.document().setNetworkLive(touching);
    views::AnalysisSettings settings = s.panel->settings();
    settings.modeCount = 6;
    s.panel->setSettings(settings);
    QSignalSpy ended(s.wiring, &app::AnalysisWiring::runEnded);
    QVERIFY(!s.panel->convertContactsButton()->isEnabled());
    QTest::mouseClick(s.panel->runButton(), Qt::LeftButton);
    QVERIFY(ended.wait(120000));
    QVERIFY2(s.wiring->outcome(), qPrintable(s.panel->statusLabel()->text()));
    const auto contacts = s.wiring->outcome()->contactConnections;
    QVERIFY(!contacts.empty());
    QCOMPARE(s.wiring->outcome()->rows.contactCount, static_cast<int>(contacts.size()));
    QVERIFY(s.panel->convertContactsButton()->isEnabled());
    QVERIFY(s.panel->convertContactsButton()->text().contains(QString::number(contacts.size())));
    const auto surface = w.document().surface();
    for (const core::Connection& c : contacts) {
      QVERIFY((c.curveA == 0 && c.curveB == 1) || (c.curveA == 1 && c.curveB == 0));
      // Where the circles meet: the point between their centres.
      const core::RestShape& r = touching.curve(c.curveA).rest;
      const core::CurveLocation l = core::locateOnCurve(r, c.tA);
      const Eigen::Vector3d p = surface->position(touching.curve(c.curveA).points[r.edgeStart(l.edge)]).normalized();
      QVERIFY(p.dot(Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0)) > std::cos(0.1));
    }
    QTest::mouseClick(s.panel->convertContactsButton(), Qt::LeftButton);
    w.settleMode();
    QCOMPARE(w.document().network().connections().size(), contacts.size());
    QCOMPARE(w.document().undoStack()->undoText(), QStringLiteral("Convert Contacts to Connections"));
    w.document().undoStack()->undo();
    QVERIFY(w.document().network().connections().empty());
  }

  void cancelStopsTheRun() {
    // The bundled bunny network: a run long enough (about a second) that the click on Cancel
    // always comes first; two circles on the sphere could finish before it on a busy machine.
    app::MainWindow w(recovery_.path());
    w.resize(1600, 1000);
    w.show();
    QString error;
    QVERIFY2(w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/bunny-network.cwk"), &error), qPrintable(error));
    const Setup s{&w, w.findChild<views::AnalysisPanel*>("analysisPanel"), w.findChild<app::AnalysisWiring*>()};
    QVERIFY(s.panel && s.wiring);
    QSignalSpy ended(s.wiring, &app::AnalysisWiring::runEnded);
    QTest::mouseClick(s.panel->runButton(), Qt::LeftButton);
    QVERIFY(s.panel->cancelButton()->isEnabled());
    QTest::mouseClick(s.panel->cancelButton(), Qt::LeftButton);
    QVERIFY(ended.wait(120000));
    QVERIFY(!s.wiring->outcome());
    QVERIFY(!s.panel->running());
    QVERIFY(s.panel->runButton()->isEnabled());
    QCOMPARE(s.panel->statusLabel()->text(), QStringLiteral("Analysis cancelled."));
    QVERIFY(s.panel->spectrumPlot()->series().empty());
  }
};

QTEST_MAIN(AnalysisDockTest)
#include "analysis_dock_test.moc"
