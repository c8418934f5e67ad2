#include "views/plot_widget.h"

#include <QApplication>
#include <QDir>
#include <QTest>
#include <cmath>

using cw::views::PlotWidget;

namespace {
int pixelsOfColour(const QImage& image, QColor c) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor p = image.pixelColor(x, y);
      if (std::abs(p.red() - c.red()) + std::abs(p.green() - c.green()) + std::abs(p.blue() - c.blue()) < 40) ++n;
    }
  return n;
}
}  // namespace

class PlotWidgetTest : public QObject {
  Q_OBJECT
private slots:
  void drawsAnEnergyCurveOnALogScale() {
    PlotWidget plot;
    plot.resize(480, 300);
    plot.setTitle("Energy per iteration");
    plot.setAxisLabels("iteration", "energy");
    plot.setLogY(true);
    PlotWidget::Series s{"energy", QColor(200, 30, 30), PlotWidget::Style::Line, {}, {}};
    for (int i = 0; i < 50; ++i) { s.x.push_back(i); s.y.push_back(1e4 * std::exp(-0.3 * i)); }
    s.x.push_back(50); s.y.push_back(0.0);  // cannot be drawn on a log axis: dropped
    plot.setSeries({s});
    const auto r = plot.dataRange();
    QCOMPARE(r[0], 0.0);
    QCOMPARE(r[1], 49.0);
    QVERIFY(std::abs(r[3] - 4.0) < 1e-12);                        // log10(1e4)
    QVERIFY(std::abs(r[2] - std::log10(1e4 * std::exp(-0.3 * 49))) < 1e-9);
    const QImage image = plot.grab().toImage();
    QDir().mkpath(CURVEWORK_SCREENSHOT_DIR);
    image.save(CURVEWORK_SCREENSHOT_DIR "/plot_energy_log.png");
    QVERIFY(pixelsOfColour(image, QColor(200, 30, 30)) > 200);  // the curve is drawn
  }

  void barsAndAppendedPointsExtendTheRange() {
    PlotWidget plot;
    plot.resize(400, 240);
    plot.setSeries({{"peaks", QColor(30, 90, 200), PlotWidget::Style::Bars, {0, 1, 2}, {3, 5, 2}}});
    plot.appendPoint(0, 3, 9);
    const auto r = plot.dataRange();
    QCOMPARE(r[1], 3.0);
    QCOMPARE(r[2], 0.0);  // bars stand on zero
    QCOMPARE(r[3], 9.0);
    const QImage image = plot.grab().toImage();
    image.save(CURVEWORK_SCREENSHOT_DIR "/plot_bars.png");
    QVERIFY(pixelsOfColour(image, QColor(30, 90, 200)) > 500);
    plot.appendPoint(5, 1, 1);  // no such series: ignored, no crash
    QCOMPARE(plot.series().size(), std::size_t(1));
  }
};

QTEST_MAIN(PlotWidgetTest)
#include "plot_widget_test.moc"
