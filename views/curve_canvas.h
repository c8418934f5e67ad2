#pragma once
#include "core/library/library_curve.h"

#include <QPointF>
#include <QWidget>
#include <optional>

class QPainter;

namespace cw::views {

/** The 2D spline editor: one library curve drawn with QPainter (y up), its control polygon,
 *  the spline, the rest-state samples the solver will use, and a curvature comb so fairness
 *  shows at a glance. It never changes the curve itself: mouse edits come out as signals in
 *  curve coordinates, and the owner shows the result through setCurve().
 *
 *  Mouse: click empty space to append a point, Shift+click to insert one into the nearest
 *  control-polygon edge, drag a point to move it, right-click a point (or select it and press
 *  Delete) to delete it. Wheel zooms about the cursor, middle-drag (or Alt+drag) pans, F fits. */
class CurveCanvas : public QWidget {
  Q_OBJECT
public:
  explicit CurveCanvas(QWidget* parent = nullptr);

  /** Shows a curve (a copy is kept); index -1 and no curve clears the canvas. Showing another
   *  index fits it to the view; the same index (an edit) keeps the view as it is. */
  void setCurve(int index, const std::optional<core::LibraryCurve>& curve);
  int curveIndex() const { return index_; }

  void fitToView();
  void setGridVisible(bool on);
  bool gridVisible() const { return grid_; }
  void setSnapToGrid(bool on);
  bool snapToGrid() const { return snap_; }
  void setCombVisible(bool on);
  bool combVisible() const { return comb_; }
  void setSamplesVisible(bool on);

  /** Grid line spacing in curve units: 1, 2 or 5 times a power of ten, at least 16 pixels. */
  double gridSpacing() const;
  /** Pixels per curve unit. */
  double zoom() const { return scale_; }
  /** Curve coordinates to widget pixels and back. */
  QPointF toWidget(const Eigen::Vector2d& p) const;
  Eigen::Vector2d toCurve(const QPointF& w) const;
  /** Index of the control point under a widget position (within the pick radius), or -1. */
  int pointAt(const QPointF& widgetPos) const;
  int selectedPoint() const { return selected_; }
  /** Zooms by `factor` keeping the curve point under `widgetPos` in place. */
  void zoomAt(const QPointF& widgetPos, double factor);

signals:
  void controlPointAdded(int curve, QPointF position);
  void controlPointInserted(int curve, int index, QPointF position);
  /** One drag's moves share a drag serial, so the owner can merge them into one undo step. */
  void controlPointMoved(int curve, int index, QPointF position, int dragSerial);
  void controlPointDeleted(int curve, int index);

protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void keyPressEvent(QKeyEvent*) override;
  void resizeEvent(QResizeEvent*) override;

private:
  Eigen::Vector2d snapped(const Eigen::Vector2d& p) const;
  /** Index at which a point inserted near `p` goes: after the nearest control-polygon edge. */
  int insertionIndex(const Eigen::Vector2d& p) const;
  void recomputeDisplay();
  void drawGrid(QPainter& painter) const;
  void drawComb(QPainter& painter) const;

  int index_ = -1;
  std::optional<core::LibraryCurve> curve_;
  // What is drawn, recomputed on each change of the curve.
  std::vector<Eigen::Vector2d> splinePath_, samples_, combBase_, combTip_;
  QString problem_;  ///< why the curve cannot be sampled yet, shown instead of the samples

  Eigen::Vector2d centre_{0, 0};
  double scale_ = 200.0;
  bool grid_ = true, snap_ = false, comb_ = true, showSamples_ = true;
  bool fitPending_ = true;

  int selected_ = -1;
  int dragging_ = -1;
  int dragSerial_ = 0;
  bool panning_ = false;
  QPointF lastMouse_;
};

}  // namespace cw::views
