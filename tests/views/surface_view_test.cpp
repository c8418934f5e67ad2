#include "core/mesh/sample_meshes.h"
#include "core/surface/limit_surface.h"
#include "views/network_display.h"
#include "views/surface_view.h"

#include "tests/app/gui_test_support.h"

#include <QApplication>
#include <QSignalSpy>
#include <QMouseEvent>
#include <QSurfaceFormat>
#include <QTest>
#include <QTimer>

namespace {

/** Asks `v` for a frame and waits until it is drawn. */
bool drawOneFrame(cw::views::SurfaceView& v) {
  QSignalSpy drawn(&v, &cw::views::SurfaceView::frameDrawn);
  v.requestFrame();
  return drawn.wait(5000);
}


/** Shows `v` at 400 x 300 and waits until it is on screen. */
bool showView(cw::views::SurfaceView& v) {
  v.resize(400, 300);
  v.show();
  return QTest::qWaitForWindowExposed(&v);
}

/** Shows `v` with the limit of a level-1 icosphere, tessellated at `level`. */
std::shared_ptr<const cw::core::LimitSurface> showSphere(cw::views::SurfaceView& v, int level = 2) {
  if (!showView(v)) return nullptr;
  auto surface = std::make_shared<const cw::core::LimitSurface>(cw::core::makeIcosphere(1));
  v.setSurface(surface, level);
  return surface;
}

}  // namespace

class SurfaceViewTest : public QObject {
  Q_OBJECT
private slots:
  void drawsPicksAndTogglesTheWireframe() {
    cw::views::SurfaceView v;
    QVERIFY(showView(v));
    const QImage empty = v.grabView();
    v.setSurface(std::make_shared<cw::core::LimitSurface>(cw::core::makeIcosphere(1)), 2);
    const QImage sphere = v.grabView();
    QVERIFY(!sphere.isNull());
    const QPoint c(sphere.width() / 2, sphere.height() / 2);
    QVERIFY(sphere.pixel(c) != empty.pixel(c));        // the surface covers the centre
    QCOMPARE(sphere.pixel(2, 2), empty.pixel(2, 2));   // and leaves the corner to the background
    QCOMPARE(qAlpha(sphere.pixel(c)), 255);            // alpha forced opaque

    Eigen::Vector3d p;
    QVERIFY(v.pickSurface(v.rect().center(), &p));
    // Loop shrinks the icosphere (limit radius about 0.7-0.9): the picked point is inside the
    // unit sphere and on the near side.
    QVERIFY(p.norm() < 1.0 + 1e-9);
    QVERIFY(p.norm() > 0.5);
    QVERIFY(!v.pickSurface(QPoint(2, 2), &p));

    v.setControlMeshVisible(true);
    QVERIFY(v.controlMeshVisible());
    const QImage wire = v.grabView();
    int changed = 0;
    for (int y = 0; y < wire.height(); y += 2)
      for (int x = 0; x < wire.width(); x += 2) changed += wire.pixel(x, y) != sphere.pixel(x, y);
    QVERIFY(changed > 50);
  }

  void aFrameIsIssuedAheadOfItsPaintAndRequestsMeanwhileGiveOneMore() {
    cw::views::SurfaceView v;
    QVERIFY(showSphere(v));
    QVERIFY(drawOneFrame(v));
    // Between VTK issuing a frame and the paint that shows it, the event loop runs (the
    // renderer's threads draw meanwhile).
    bool loopRan = false, loopRanBeforePaint = false;
    int submitted = 0, drawn = 0;
    std::vector<int> submittedAtDraw;
    QObject::connect(&v, &cw::views::SurfaceView::frameSubmitted, &v, [&] {
      ++submitted;
      loopRan = false;
      QTimer::singleShot(0, &v, [&] { loopRan = true; });
      if (submitted == 1)  // requests while that frame is on its way: one more frame, not five
        for (int k = 0; k < 5; ++k) v.requestFrame();
    });
    QObject::connect(&v, &cw::views::SurfaceView::frameDrawn, &v, [&] {
      ++drawn;
      if (drawn == 1) loopRanBeforePaint = loopRan;
      submittedAtDraw.push_back(submitted);
    });
    v.requestFrame();
    QTRY_COMPARE_WITH_TIMEOUT(drawn, 2, 5000);
    QTest::qWait(300);  // nothing left to draw: no further frame
    QVERIFY(loopRanBeforePaint);
    QCOMPARE(submitted, 2);
    QCOMPARE(drawn, 2);
    // The second frame was issued after the first was shown, with the requests' state.
    QCOMPARE(submittedAtDraw, (std::vector<int>{1, 2}));
  }

  void hoveringMovesPickOnlyWhenAsked() {
    cw::views::SurfaceView v;
    QVERIFY(showSphere(v));
    std::vector<cw::views::PointerEvent> seen;
    v.setPointerHandler([&](const cw::views::PointerEvent& e) {
      seen.push_back(e);
      return e.kind != cw::views::PointerEvent::Kind::Move || e.buttons != Qt::NoButton;
    });
    const QPoint c = v.rect().center();
    QTest::mouseMove(&v, c + QPoint(5, 0));
    QTest::mouseMove(&v, c);
    QCOMPARE(v.handlerPickCount(), 0);  // hovering: no ray cast
    QVERIFY(!seen.empty());
    QVERIFY(!seen.back().hit);
    // A drag picks on every step: the mode follows the surface point.
    QTest::mousePress(&v, Qt::LeftButton, {}, c);
    QMouseEvent drag(QEvent::MouseMove, QPointF(c + QPoint(10, 5)), v.mapToGlobal(QPointF(c + QPoint(10, 5))),
                     Qt::NoButton, Qt::LeftButton, {});
    QApplication::sendEvent(&v, &drag);
    QTest::mouseRelease(&v, Qt::LeftButton, {}, c + QPoint(10, 5));
    QCOMPARE(v.handlerPickCount(), 3);  // press, move, release
    QVERIFY(seen.back().hit);
    // A mode that shows something under the pointer asks for hovering picks.
    v.setHoverPicks(true);
    // A hover move is the window system's (QTest moves the real pointer): it arrives through
    // the view's native GL window, a moment later.
    QTest::mouseMove(&v, c + QPoint(2, 0));
    QTRY_COMPARE(v.handlerPickCount(), 4);
    QVERIFY(seen.back().hit);
  }

  void picksACurveNearThePointerUnlessTheSurfaceHidesIt() {
    cw::views::SurfaceView v;
    QVERIFY(showSphere(v));
    // A thin curve across the front of the sphere, through the centre of the view.
    const QPoint c = v.rect().center();
    cw::views::NetworkDisplay d;
    d.radius = 0.004;
    cw::views::NetworkDisplay::Curve curve;
    for (int x = -60; x <= 60; x += 6) {
      Eigen::Vector3d p;
      QVERIFY(v.pickSurface(c + QPoint(x, 0), &p));
      curve.points.push_back(p * 1.002);
    }
    d.curves.push_back(curve);
    v.setNetwork(d);
    QTest::qWait(30);
    Eigen::Vector3d at;
    QCOMPARE(v.pickCurve(c + QPoint(10, 0), &at), 0);  // on it
    QCOMPARE(v.pickCurve(c + QPoint(10, 6), &at), 0);  // a near miss still picks it
    const QPoint back = v.project(at);
    QVERIFY2(std::abs(back.x() - (c.x() + 10)) <= 2 && std::abs(back.y() - c.y()) <= 2,
             qPrintable(QString("%1,%2").arg(back.x()).arg(back.y())));  // the point under the pointer
    QCOMPARE(v.pickCurve(c + QPoint(10, 25), &at), -1);  // too far
    // Behind the sphere it is hidden: a press there is on the surface, not on the curve.
    v.rotateCamera(180, 0);
    QTest::qWait(30);
    QCOMPARE(v.pickCurve(v.project(curve.points[10]), &at), -1);
    QCOMPARE(v.pickCurve(v.project(curve.points[10]) + QPoint(0, 5), &at), -1);
  }

  // A solver step or a drag moves some curves: their tubes move in place (the actors stay, so
  // picks keep working) and the unmoved ones are not touched; new curves build new actors.
  void movedCurvesUpdateTheirTubesInPlace() {
    cw::views::SurfaceView v;
    QVERIFY(showSphere(v));
    const QPoint c = v.rect().center();
    Eigen::Vector3d at;
    cw::views::NetworkDisplay d;
    d.radius = 0.01;
    for (int row : {-40, 0, 40}) {
      cw::views::NetworkDisplay::Curve curve;
      for (int x = -60; x <= 60; x += 6) {
        Eigen::Vector3d p;
        QVERIFY(v.pickSurface(c + QPoint(x, row), &p));
        curve.points.push_back(p * 1.01);
      }
      d.curves.push_back(curve);
    }
    v.setNetwork(d);
    QCOMPARE(v.lastNetworkUpdate().rebuilt, 3);
    QTest::qWait(30);
    QCOMPARE(v.pickCurve(c + QPoint(0, 40), &at), 2);
    // Curve 2 slides up onto where curve 1 was; curve 1 goes down; curve 0 stays.
    cw::views::NetworkDisplay moved = d;
    moved.curves[2].points = d.curves[1].points;
    moved.curves[1].points = d.curves[2].points;
    moved.curves[0].state = cw::views::CurveState::Selected;  // a highlight is no move
    v.setNetwork(moved);
    QCOMPARE(v.lastNetworkUpdate().rebuilt, 0);
    QCOMPARE(v.lastNetworkUpdate().moved, 2);
    QTest::qWait(30);
    QCOMPARE(v.pickCurve(c + QPoint(0, 0), &at), 2);  // the tube drawn where it now is
    QCOMPARE(v.pickCurve(c + QPoint(0, 40), &at), 1);
    QCOMPARE(v.pickCurve(c + QPoint(0, -40), &at), 0);
    v.setNetwork(moved);  // nothing moved
    QCOMPARE(v.lastNetworkUpdate().moved, 0);
    moved.curves.pop_back();  // a curve deleted: new actors
    v.setNetwork(moved);
    QCOMPARE(v.lastNetworkUpdate().rebuilt, 2);
    QTest::qWait(30);
    QCOMPARE(v.pickCurve(c + QPoint(0, 0), &at), -1);
  }

  // Slow full frames while the network moves: the coarse surface stands in, and the full one
  // comes back once the network has rested. Fast frames never switch.
  void slowFramesDrawACoarseSurfaceWhileTheNetworkMoves() {
    cw::views::SurfaceView v;
    const auto surface = showSphere(v, 3);
    QVERIFY(surface);
    QVERIFY(drawOneFrame(v));
    QVERIFY(v.lastFullFrameMs() > 0);
    cw::views::NetworkDisplay d;
    d.radius = 0.01;
    d.curves.push_back({{Eigen::Vector3d(0, 0, 1.01), Eigen::Vector3d(0.1, 0, 1.0)}, false, cw::views::CurveState::Idle});
    v.setInteractiveFrameBudget(1e9);  // every frame is fast enough
    v.setNetwork(d);
    QVERIFY(!v.drawingCoarseSurface());
    v.setInteractiveFrameBudget(0.0);  // every frame is too slow
    for (int step = 0; step < 5; ++step) {
      d.curves[0].points[1].y() += 0.01;
      v.setNetwork(d);
      QVERIFY(v.drawingCoarseSurface());
      QTest::qWait(50);  // moving on: still coarse
    }
    QTRY_VERIFY_WITH_TIMEOUT(!v.drawingCoarseSurface(), 2000);  // at rest: the full surface again
    // Picks meanwhile hit the exact surface, whatever is drawn.
    Eigen::Vector3d at;
    QVERIFY(v.pickSurface(v.rect().center(), &at));
    QVERIFY(surface->closestPoint(at).distance < 1e-9 * surface->scale());
  }

  // The stand-in is also drawn at half the resolution and scaled up: on the screen itself (the
  // view draws in a native window) it fills the view as the full frame does, and pointer
  // positions still name the same places.
  void theStandInFillsTheViewAtReducedResolution() {
    cw::views::SurfaceView v;
    const auto surface = showSphere(v, 3);
    QVERIFY(surface);
    QVERIFY(drawOneFrame(v));
    const QImage still = cw::test::onScreen(v);
    const QPoint c = v.rect().center() + QPoint(20, -10);
    Eigen::Vector3d atFull;
    QVERIFY(v.pickSurface(c, &atFull));
    const QPoint projected = v.project(atFull);

    v.setInteractiveFrameBudget(0.0);  // every full frame is too slow
    v.noteMotion();
    QVERIFY(drawOneFrame(v));
    QVERIFY(v.drawingCoarseSurface());
    QCOMPARE(v.drawnResolution(), 0.5);
    const QImage moving = cw::test::onScreen(v);
    cw::test::saveShot(still, "view_still.png");
    cw::test::saveShot(moving, "view_stand_in.png");
    // The same sphere in the same place: only shading and edges differ (a stand-in drawn into
    // a quarter of the view, or upside down, would differ over a large share of it).
    QVERIFY2(cw::test::differingPixels(still, moving) < still.width() * still.height() / 20,
             qPrintable(QString::number(cw::test::differingPixels(still, moving))));
    Eigen::Vector3d atReduced;
    QVERIFY(v.pickSurface(c, &atReduced));
    QVERIFY2((atReduced - atFull).norm() < 0.02 * surface->scale(), "a pick at half resolution hit elsewhere");
    QVERIFY((v.project(atFull) - projected).manhattanLength() <= 2);

    QTRY_VERIFY_WITH_TIMEOUT(v.drawnResolution() == 1.0, 2000);  // at rest: full resolution again
  }
};

int main(int argc, char** argv) {
  cw::views::SurfaceView::useVtkSurfaceFormat();
  QApplication app(argc, argv);
  SurfaceViewTest t;
  return QTest::qExec(&t, argc, argv);
}
#include "surface_view_test.moc"
