#pragma once
#include <QColor>
#include <array>
#include <QString>
#include <QWidget>
#include <vector>

namespace cw::views {

/** A small 2D plot for the figures designers read faster as a picture than as numbers:
 *  energy per Newton iteration, eigenvalue spectra, score histograms. Lines, points or bars;
 *  linear or logarithmic y. Drawn with QPainter, so it needs no extra charting library. */
class PlotWidget : public QWidget {
  Q_OBJECT
public:
  enum class Style { Line, Points, Bars };
  struct Series {
    QString name;
    QColor color;
    Style style = Style::Line;
    std::vector<double> x, y;
  };

  explicit PlotWidget(QWidget* parent = nullptr);

  void setTitle(const QString& title);
  void setAxisLabels(const QString& x, const QString& y);
  /** Log scale drops non-positive values from view (they cannot be drawn). */
  void setLogY(bool logY);
  bool logY() const { return logY_; }
  void setSeries(std::vector<Series> series);
  void appendPoint(int seriesIndex, double x, double y);
  void clear();
  const std::vector<Series>& series() const { return series_; }

  /** The plotted data range after log transform, for tests: {xmin, xmax, ymin, ymax}. */
  std::array<double, 4> dataRange() const;

  QSize sizeHint() const override { return {360, 220}; }

protected:
  void paintEvent(QPaintEvent*) override;

private:
  QString title_, xLabel_, yLabel_;
  bool logY_ = false;
  std::vector<Series> series_;
};

}  // namespace cw::views
