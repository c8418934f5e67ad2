#include "core/mesh/sample_meshes.h"
#include "core/surface/limit_surface.h"
#include "views/surface_view.h"

#include <QApplication>
#include <QSurfaceFormat>
#include <QTest>

class SurfaceViewTest : public QObject {
  Q_OBJECT
private slots:
  void drawsPicksAndTogglesTheWireframe() {
    cw::views::SurfaceView v;
    v.resize(400, 300);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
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
};

int main(int argc, char** argv) {
  cw::views::SurfaceView::useVtkSurfaceFormat();
  QApplication app(argc, argv);
  SurfaceViewTest t;
  return QTest::qExec(&t, argc, argv);
}
#include "surface_view_test.moc"
