#include "views/curve_canvas.h"

#include "core/library/curve_sampling.h"
#include "core/util/input_error.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace cw::views {
namespace {

using Eigen::Vector2d;

constexpr double kPickRadius = 8.0;   // pixels
constexpr int kPathStepsPerSegment = 24;
constexpr int kMinCombSamples = 240;  // the comb needs more than the solver's samples to read

// Serials are unique for the program's life, so a drag never merges with an earlier one,
// even from another canvas.
int nextDragSerial() {
  static int serial = 0;
  return ++serial;
}

double distanceToSegment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

QPointF toQ(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

}  // namespace

CurveCanvas::CurveCanvas(QWidget* parent) : QWidget(parent) {
  setObjectName("curveCanvas");
  setMinimumSize(240, 200);
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void CurveCanvas::setCurve(int index, const std::optional<core::LibraryCurve>& curve) {
  const bool other = index != index_;
  index_ = curve ? index : -1;
  curve_ = curve;
  if (other) {
    selected_ = dragging_ = -1;
    fitPending_ = true;
  }
  const int count = curve_ ? static_cast<int>(curve_->controlPoints.size()) : 0;
  if (selected_ >= count) selected_ = -1;
  if (dragging_ >= count) dragging_ = -1;
  recomputeDisplay();
  if (fitPending_) fitToView();
  update();
}

void CurveCanvas::recomputeDisplay() {
  splinePath_.clear();
  samples_.clear();
  combBase_.clear();
  combTip_.clear();
  problem_.clear();
  if (!curve_) return;
  if (!curve_->isComplete()) {
    problem_ = tr("%1 more control point(s) to make a curve")
                   .arg(curve_->minimumControlPoints() - static_cast<int>(curve_->controlPoints.size()));
    return;
  }
  const core::SplineShape shape(*curve_);
  const int steps = shape.segmentCount() * kPathStepsPerSegment;
  for (int i = 0; i <= steps; ++i) splinePath_.push_back(shape.point(static_cast<double>(i) / kPathStepsPerSegment));
  try {
    samples_ = core::sampleRestState(*curve_).points;
    // Comb: discrete curvature (turning angle over Voronoi length) along the outward normal.
    // Scaled by the 90th percentile of |curvature| (a sharp tip would otherwise flatten the
    // rest of the comb), teeth clipped at a sixth of the curve's size.
    const core::RestState dense = core::sampleRestState(*curve_, std::max(kMinCombSamples, 4 * curve_->sampleCount));
    const int n = dense.vertexCount();
    std::vector<double> kappa(static_cast<std::size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) {
      if (!dense.closed && (i == 0 || i == n - 1)) continue;
      const double lPrev = dense.edgeLengths[static_cast<std::size_t>((i + n - 1) % n)];
      const double lNext = dense.edgeLengths[static_cast<std::size_t>(i % dense.edgeLengths.size())];
      kappa[static_cast<std::size_t>(i)] = dense.turningAngles[static_cast<std::size_t>(i)] / (0.5 * (lPrev + lNext));
    }
    std::vector<double> magnitudes;
    for (double k : kappa) magnitudes.push_back(std::abs(k));
    const auto p90 = magnitudes.begin() + static_cast<std::ptrdiff_t>(0.9 * (magnitudes.size() - 1));
    std::nth_element(magnitudes.begin(), p90, magnitudes.end());
    const double typicalK = *p90;
    Vector2d lo = dense.points.front(), hi = lo;
    for (const auto& p : dense.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double size = (hi - lo).maxCoeff();
    const double gain = typicalK > 0 ? 0.1 * size / typicalK : 0.0;
    const double longest = size / 6;
    for (int i = 0; i < n; ++i) {
      const Vector2d& p = dense.points[static_cast<std::size_t>(i)];
      const Vector2d prev = dense.points[static_cast<std::size_t>(i > 0 ? i - 1 : (dense.closed ? n - 1 : 0))];
      const Vector2d next = dense.points[static_cast<std::size_t>(i + 1 < n ? i + 1 : (dense.closed ? 0 : n - 1))];
      Vector2d t = next - prev;
      if (t.norm() == 0) continue;
      t.normalize();
      const Vector2d left(-t.y(), t.x());
      // Teeth point away from the centre of curvature, the usual CAD convention.
      combBase_.push_back(p);
      combTip_.push_back(p - std::clamp(gain * kappa[static_cast<std::size_t>(i)], -longest, longest) * left);
    }
  } catch (const core::InputError& e) {
    problem_ = QString::fromUtf8(e.what());
  }
}

void CurveCanvas::fitToView() {
  fitPending_ = false;
  std::vector<Vector2d> pts = splinePath_;
  if (curve_) pts.insert(pts.end(), curve_->controlPoints.begin(), curve_->controlPoints.end());
  if (pts.empty()) {
    centre_ = {0, 0};
    scale_ = 0.8 * std::min(width(), height());
    update();
    return;
  }
  Vector2d lo = pts.front(), hi = lo;
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  centre_ = 0.5 * (lo + hi);
  const Vector2d extent = (hi - lo).cwiseMax(Vector2d(1e-3, 1e-3));
  scale_ = 0.8 * std::min(width() / extent.x(), height() / extent.y());
  scale_ = std::clamp(scale_, 1e-3, 1e7);
  update();
}

void CurveCanvas::setGridVisible(bool on) {
  grid_ = on;
  update();
}
void CurveCanvas::setSnapToGrid(bool on) { snap_ = on; }
void CurveCanvas::setCombVisible(bool on) {
  comb_ = on;
  update();
}
void CurveCanvas::setSamplesVisible(bool on) {
  showSamples_ = on;
  update();
}

double CurveCanvas::gridSpacing() const {
  const double minUnits = 16.0 / scale_;
  double base = std::pow(10.0, std::floor(std::log10(minUnits)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (base * m >= minUnits) return base * m;
  return base * 10;
}

QPointF CurveCanvas::toWidget(const Eigen::Vector2d& p) const {
  return {width() / 2.0 + (p.x() - centre_.x()) * scale_, height() / 2.0 - (p.y() - centre_.y()) * scale_};
}

Eigen::Vector2d CurveCanvas::toCurve(const QPointF& w) const {
  return {centre_.x() + (w.x() - width() / 2.0) / scale_, centre_.y() - (w.y() - height() / 2.0) / scale_};
}

int CurveCanvas::pointAt(const QPointF& widgetPos) const {
  if (!curve_) return -1;
  int best = -1;
  double bestD = kPickRadius;
  for (std::size_t i = 0; i < curve_->controlPoints.size(); ++i) {
    const QPointF d = toWidget(curve_->controlPoints[i]) - widgetPos;
    const double dist = std::hypot(d.x(), d.y());
    if (dist <= bestD) {
      bestD = dist;
      best = static_cast<int>(i);
    }
  }
  return best;
}

void CurveCanvas::zoomAt(const QPointF& widgetPos, double factor) {
  const Vector2d before = toCurve(widgetPos);
  scale_ = std::clamp(scale_ * factor, 1e-3, 1e7);
  centre_ += before - toCurve(widgetPos);
  update();
}

Eigen::Vector2d CurveCanvas::snapped(const Eigen::Vector2d& p) const {
  if (!snap_) return p;
  const double g = gridSpacing();
  return {std::round(p.x() / g) * g, std::round(p.y() / g) * g};
}

int CurveCanvas::insertionIndex(const Eigen::Vector2d& p) const {
  const auto& cp = curve_->controlPoints;
  const int m = static_cast<int>(cp.size());
  if (m < 2) return m;
  const int edges = curve_->closed ? m : m - 1;
  int best = m;  // past the end when no edge is nearer than the last point
  double bestD = (cp.back() - p).norm();
  for (int e = 0; e < edges; ++e) {
    const double d = distanceToSegment(p, cp[static_cast<std::size_t>(e)], cp[static_cast<std::size_t>((e + 1) % m)]);
    if (d < bestD) {
      bestD = d;
      best = e + 1;
    }
  }
  if (!curve_->closed && (cp.front() - p).norm() < bestD) best = 0;
  return best;
}

void CurveCanvas::mousePressEvent(QMouseEvent* e) {
  setFocus(Qt::MouseFocusReason);
  lastMouse_ = e->position();
  if (e->button() == Qt::MiddleButton || (e->button() == Qt::LeftButton && (e->modifiers() & Qt::AltModifier))) {
    panning_ = true;
    return;
  }
  if (!curve_) return;
  const int hit = pointAt(e->position());
  if (e->button() == Qt::RightButton) {
    if (hit >= 0) emit controlPointDeleted(index_, hit);
    return;
  }
  if (e->button() != Qt::LeftButton) return;
  const Vector2d p = snapped(toCurve(e->position()));
  if (hit >= 0) {
    selected_ = dragging_ = hit;
    dragSerial_ = nextDragSerial();
    update();
  } else if ((e->modifiers() & Qt::ShiftModifier) || (curve_->closed && curve_->isComplete())) {
    // A closed curve has no end to append to: a point goes into the nearest segment, or the
    // curve would cross itself back to its first point.
    const int at = insertionIndex(p);
    selected_ = at;
    emit controlPointInserted(index_, at, toQ(p));
  } else {
    selected_ = static_cast<int>(curve_->controlPoints.size());
    emit controlPointAdded(index_, toQ(p));
  }
}

void CurveCanvas::mouseMoveEvent(QMouseEvent* e) {
  if (panning_) {
    const QPointF d = e->position() - lastMouse_;
    centre_ += Vector2d(-d.x() / scale_, d.y() / scale_);
    lastMouse_ = e->position();
    update();
    return;
  }
  if (dragging_ >= 0 && curve_ && (e->buttons() & Qt::LeftButton))
    emit controlPointMoved(index_, dragging_, toQ(snapped(toCurve(e->position()))), dragSerial_);
}

void CurveCanvas::mouseReleaseEvent(QMouseEvent*) {
  panning_ = false;
  dragging_ = -1;
}

void CurveCanvas::wheelEvent(QWheelEvent* e) {
  const double steps = e->angleDelta().y() / 120.0;
  if (steps != 0) zoomAt(e->position(), std::pow(1.2, steps));
  e->accept();
}

void CurveCanvas::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_F) {
    fitToView();
  } else if ((e->key() == Qt::Key_Delete || e->key() == Qt::Key_Backspace) && curve_ && selected_ >= 0 &&
             selected_ < static_cast<int>(curve_->controlPoints.size())) {
    emit controlPointDeleted(index_, selected_);
  } else {
    QWidget::keyPressEvent(e);
  }
}

void CurveCanvas::resizeEvent(QResizeEvent*) {
  if (fitPending_ || !curve_) fitToView();
}

void CurveCanvas::drawGrid(QPainter& painter) const {
  const double g = gridSpacing();
  const Vector2d lo = toCurve(QPointF(0, height())), hi = toCurve(QPointF(width(), 0));
  const QPen minor(QColor(228, 230, 236), 1), major(QColor(205, 208, 218), 1), axis(QColor(170, 175, 190), 1);
  for (int axisIndex = 0; axisIndex < 2; ++axisIndex) {
    const double from = std::floor((axisIndex == 0 ? lo.x() : lo.y()) / g);
    const double to = std::ceil((axisIndex == 0 ? hi.x() : hi.y()) / g);
    for (double k = from; k <= to; ++k) {
      const double v = k * g;
      const long long ki = std::llround(k);
      painter.setPen(ki == 0 ? axis : (ki % 5 == 0 ? major : minor));
      if (axisIndex == 0) {
        const double x = toWidget(Vector2d(v, 0)).x();
        painter.drawLine(QPointF(x, 0), QPointF(x, height()));
      } else {
        const double y = toWidget(Vector2d(0, v)).y();
        painter.drawLine(QPointF(0, y), QPointF(width(), y));
      }
    }
  }
}

void CurveCanvas::drawComb(QPainter& painter) const {
  if (combBase_.empty()) return;
  painter.setPen(QPen(QColor(214, 90, 160, 110), 1));
  for (std::size_t i = 0; i < combBase_.size(); ++i) painter.drawLine(toWidget(combBase_[i]), toWidget(combTip_[i]));
  QPainterPath envelope;
  envelope.moveTo(toWidget(combTip_.front()));
  for (std::size_t i = 1; i < combTip_.size(); ++i) envelope.lineTo(toWidget(combTip_[i]));
  if (curve_ && curve_->closed) envelope.closeSubpath();
  painter.setPen(QPen(QColor(190, 50, 130, 200), 1.2));
  painter.drawPath(envelope);
}

void CurveCanvas::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(250, 250, 252));
  painter.setRenderHint(QPainter::Antialiasing, true);
  if (grid_) drawGrid(painter);
  if (!curve_) {
    painter.setPen(QColor(120, 120, 130));
    painter.drawText(rect(), Qt::AlignCenter, tr("Add a curve to the library to edit it here."));
    return;
  }
  const auto& cp = curve_->controlPoints;
  // Control polygon.
  if (cp.size() >= 2) {
    painter.setPen(QPen(QColor(150, 155, 170), 1, Qt::DashLine));
    for (std::size_t i = 0; i + 1 < cp.size(); ++i) painter.drawLine(toWidget(cp[i]), toWidget(cp[i + 1]));
    if (curve_->closed && cp.size() >= 3) painter.drawLine(toWidget(cp.back()), toWidget(cp.front()));
  }
  if (comb_) drawComb(painter);
  // The spline.
  if (splinePath_.size() >= 2) {
    QPainterPath path;
    path.moveTo(toWidget(splinePath_.front()));
    for (std::size_t i = 1; i < splinePath_.size(); ++i) path.lineTo(toWidget(splinePath_[i]));
    painter.setPen(QPen(QColor(30, 60, 140), 2.2, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    painter.drawPath(path);
  }
  // Rest-state samples.
  if (showSamples_) {
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(240, 140, 20));
    for (const auto& s : samples_) painter.drawEllipse(toWidget(s), 2.6, 2.6);
  }
  // Control points: the first one ringed, to show where the curve starts.
  for (std::size_t i = 0; i < cp.size(); ++i) {
    const QPointF w = toWidget(cp[i]);
    const bool sel = static_cast<int>(i) == selected_;
    painter.setPen(QPen(sel ? QColor(200, 30, 30) : QColor(40, 40, 50), 1.4));
    painter.setBrush(sel ? QColor(255, 120, 100) : QColor(255, 255, 255));
    painter.drawRect(QRectF(w.x() - 4, w.y() - 4, 8, 8));
    if (i == 0) {
      painter.setBrush(Qt::NoBrush);
      painter.drawEllipse(w, 7.5, 7.5);
    }
  }
  // Caption and hints.
  painter.setPen(QColor(60, 60, 70));
  const QString kind = curve_->spline == core::SplineType::BSpline ? tr("B-spline") : tr("Catmull-Rom");
  painter.drawText(QRectF(8, 6, width() - 16, 20), Qt::AlignLeft | Qt::AlignVCenter,
                   tr("%1  -  %2, %3, %4 points, %5 samples")
                       .arg(QString::fromStdString(curve_->name), curve_->closed ? tr("closed") : tr("open"), kind)
                       .arg(cp.size())
                       .arg(curve_->sampleCount));
  if (!problem_.isEmpty()) {
    painter.setPen(QColor(170, 60, 40));
    painter.drawText(QRectF(8, 24, width() - 16, 20), Qt::AlignLeft | Qt::AlignVCenter, problem_);
  }
  const QString hint = tr("Click: add   Shift+click: insert   Drag: move   Right-click: delete   "
                          "Wheel: zoom   Middle-drag: pan   F: fit");
  QFont small = font();
  small.setPointSizeF(small.pointSizeF() * 0.85);
  painter.setFont(small);
  const QRectF hintBox(0, height() - 20, width(), 20);
  painter.fillRect(hintBox, QColor(250, 250, 252, 220));
  painter.setPen(QColor(110, 110, 125));
  painter.drawText(hintBox.adjusted(8, 0, -8, 0), Qt::AlignLeft | Qt::AlignVCenter | Qt::TextWordWrap,
                   painter.fontMetrics().elidedText(hint, Qt::ElideRight, width() - 16));
}

}  // namespace cw::views
