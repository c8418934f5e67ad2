// The SurfaceView's overlays over the surface and network: the analysis heatmap, the mode
// shape, the printable solid, print markers and the sizing field's colours.
#include "views/sketch_display.h"
#include "views/surface_scene.h"
#include "views/surface_view.h"
#include "views/surface_view_internals.h"

namespace cw::views {

QString SurfaceView::scalarBarTitle() const { return QString::fromStdString(d_->scene.scalarBarTitle()); }

void SurfaceView::setVirtualEdges(const std::vector<ScoredSegment>& edges, double lo, double hi) {
  d_->scene.setVirtualEdges(edges, lo, hi);
  requestFrame();
}

bool SurfaceView::virtualEdgesVisible() const { return d_->scene.virtualEdgesVisible(); }

void SurfaceView::setModeShape(const std::vector<std::vector<Eigen::Vector3d>>& polylines) {
  d_->scene.setModeShape(polylines);
  requestFrame();
}

bool SurfaceView::modeShapeVisible() const { return d_->scene.modeShapeVisible(); }

void SurfaceView::setSliceCurves(const std::vector<std::vector<Eigen::Vector3d>>& before,
                                 const std::vector<std::vector<Eigen::Vector3d>>& after) {
  d_->scene.setSliceCurves(before, after);
  requestFrame();
}

int SurfaceView::sliceCurvesShown() const { return d_->scene.sliceCurvesShown(); }

void SurfaceView::setSolid(std::shared_ptr<const SolidPreview> solid) {
  d_->scene.setSolid(std::move(solid));
  requestFrame();
}

void SurfaceView::setSolidShown(bool shown) {
  d_->scene.setSolidShown(shown);
  requestFrame();
}

bool SurfaceView::solidShown() const { return d_->scene.solidShown(); }

void SurfaceView::setPrintMarkers(const std::vector<Eigen::Vector3d>& at, double radius) {
  d_->scene.setPrintMarkers(at, radius);
  requestFrame();
}

void SurfaceView::setSurfaceField(const std::vector<double>& perControlVertex, double lo, double hi,
                                  const QString& title) {
  d_->scene.setSurfaceField(perControlVertex, lo, hi, title.toStdString());
  requestFrame();
}

void SurfaceView::setSketch(const SketchDisplay& sketch) {
  d_->scene.setSketch(sketch);
  requestFrame();
}

int SurfaceView::sketchCurvesShown() const { return d_->scene.sketchCurvesShown(); }

bool SurfaceView::surfaceFieldVisible() const { return d_->scene.surfaceFieldVisible(); }

}  // namespace cw::views
