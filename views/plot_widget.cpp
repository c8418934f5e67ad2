#include "views/plot_widget.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::views {
namespace {

/** Whole numbers print in full (iteration 12000, not 1.2e+04); others with 4 digits. */
QString axisNumber(double v) {
  if (std::abs(v) < 1e9 && std::abs(v - std::round(v)) < 1e-9 * std::max(1.0, std::abs(v)))
    return QString::number(static_cast<long long>(std::llround(v)));
  return QString::number(v, 'g', 4);
}

/** "Nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks. */
double niceStep(double span, int target) {
  if (!(span > 0)) return 1.0;
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  return (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
}

QString tickLabel(double v, bool logY) {
  if (logY) return QStringLiteral("1e%1").arg(static_cast<int>(std::round(v)));
  return axisNumber(v);
}

}  // namespace

PlotWidget::PlotWidget(QWidget* parent) : QWidget(parent) {
  setMinimumSize(200, 120);
  setAutoFillBackground(true);
}

void PlotWidget::setTitle(const QString& title) { title_ = title; update(); }
void PlotWidget::setAxisLabels(const QString& x, const QString& y) { xLabel_ = x; yLabel_ = y; update(); }
void PlotWidget::setLogY(bool logY) { logY_ = logY; update(); }
void PlotWidget::setSeries(std::vector<Series> series) { series_ = std::move(series); update(); }
void PlotWidget::clear() { for (auto& s : series_) { s.x.clear(); s.y.clear(); } update(); }

void PlotWidget::appendPoint(int seriesIndex, double x, double y) {
  if (seriesIndex < 0 || seriesIndex >= static_cast<int>(series_.size())) return;
  series_[seriesIndex].x.push_back(x);
  series_[seriesIndex].y.push_back(y);
  update();
}

std::array<double, 4> PlotWidget::dataRange() const {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series_)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (logY_ && s.y[i] <= 0)) continue;
      const double y = logY_ ? std::log10(s.y[i]) : s.y[i];
      x0 = std::min(x0, s.x[i]); x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, y); y1 = std::max(y1, y);
      if (s.style == Style::Bars && !logY_) { y0 = std::min(y0, 0.0); y1 = std::max(y1, 0.0); }
    }
  if (!(x0 <= x1)) return {0, 1, 0, 1};
  if (x0 == x1) { x0 -= 0.5; x1 += 0.5; }
  if (y0 == y1) { y0 -= 0.5; y1 += 0.5; }
  return {x0, x1, y0, y1};
}

void PlotWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), palette().base());
  const QFontMetrics fm = p.fontMetrics();
  const int left = fm.horizontalAdvance(QStringLiteral("-0.0000e+00")) + 6, bottom = 2 * fm.height() + 6;
  const int top = title_.isEmpty() ? 8 : fm.height() + 10, right = 12;
  const QRectF area(left, top, std::max(10, width() - left - right), std::max(10, height() - top - bottom));
  if (!title_.isEmpty()) p.drawText(QRectF(0, 2, width(), fm.height() + 4), Qt::AlignHCenter, title_);

  const auto [x0, x1, y0, y1] = dataRange();
  auto mapX = [&, x0 = x0, x1 = x1](double x) { return area.left() + (x - x0) / (x1 - x0) * area.width(); };
  auto mapY = [&, y0 = y0, y1 = y1](double y) { return area.bottom() - (y - y0) / (y1 - y0) * area.height(); };

  // Grid and ticks.
  p.setPen(QPen(palette().mid().color(), 0.5, Qt::DotLine));
  // As many x ticks as their labels leave room for.
  const int labelWidth = fm.horizontalAdvance(axisNumber(std::max(std::abs(x0), std::abs(x1))) + QStringLiteral("00"));
  const int xTicks = std::clamp(static_cast<int>(area.width()) / std::max(1, labelWidth), 2, 8);
  const double xs = niceStep(x1 - x0, xTicks), ys = logY_ ? std::max(1.0, std::round(niceStep(y1 - y0, 5))) : niceStep(y1 - y0, 5);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-12 * xs; x += xs) {
    p.drawLine(QPointF(mapX(x), area.top()), QPointF(mapX(x), area.bottom()));
    p.save(); p.setPen(palette().text().color());
    p.drawText(QRectF(mapX(x) - 40, area.bottom() + 2, 80, fm.height()), Qt::AlignHCenter, axisNumber(x));
    p.restore();
  }
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-12 * ys; y += ys) {
    p.drawLine(QPointF(area.left(), mapY(y)), QPointF(area.right(), mapY(y)));
    p.save(); p.setPen(palette().text().color());
    p.drawText(QRectF(0, mapY(y) - fm.height() / 2.0, left - 4, fm.height()), Qt::AlignRight | Qt::AlignVCenter, tickLabel(y, logY_));
    p.restore();
  }
  p.setPen(palette().text().color());
  p.drawRect(area);
  p.drawText(QRectF(area.left(), height() - fm.height() - 2, area.width(), fm.height()), Qt::AlignHCenter, xLabel_);
  if (!yLabel_.isEmpty()) {
    p.save();
    p.translate(fm.height() / 2.0 + 1, area.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-area.height() / 2, -fm.height() / 2.0, area.height(), fm.height()), Qt::AlignCenter,
               yLabel_);
    p.restore();
  }

  // Data, clipped to the plot area.
  p.setClipRect(area.adjusted(-1, -1, 1, 1));
  int legendRow = 0;
  for (const auto& s : series_) {
    QPen pen(s.color, 1.6);
    p.setPen(pen);
    QPainterPath path;
    bool started = false;
    const double barWidth = s.x.size() > 1 ? 0.8 * area.width() / s.x.size() : area.width() * 0.5;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i]) || (logY_ && s.y[i] <= 0)) { started = false; continue; }
      const QPointF q(mapX(s.x[i]), mapY(logY_ ? std::log10(s.y[i]) : s.y[i]));
      switch (s.style) {
        case Style::Line:
          if (started) path.lineTo(q); else path.moveTo(q);
          started = true;
          break;
        case Style::Points: p.setBrush(s.color); p.drawEllipse(q, 2.5, 2.5); break;
        case Style::Bars: {
          const double base = logY_ ? area.bottom() : mapY(0.0);
          p.fillRect(QRectF(q.x() - barWidth / 2, std::min(q.y(), base), barWidth, std::abs(base - q.y())), s.color);
          break;
        }
      }
    }
    if (s.style == Style::Line) { p.setBrush(Qt::NoBrush); p.drawPath(path); }
    if (!s.name.isEmpty()) {
      const QPointF at(area.right() - 8 - fm.horizontalAdvance(s.name), area.top() + 4 + legendRow * (fm.height() + 2));
      p.fillRect(QRectF(at.x() - 16, at.y() + fm.height() / 2.0 - 1, 12, 3), s.color);
      p.setPen(palette().text().color());
      p.drawText(QRectF(at.x(), at.y(), fm.horizontalAdvance(s.name) + 2, fm.height()), s.name);
      ++legendRow;
    }
  }
}

}  // namespace cw::views
