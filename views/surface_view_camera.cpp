// The SurfaceView's camera: reset, turn, focus on a spot, and the pose saved with a project.
#include "views/surface_view_internals.h"

#include "core/surface/limit_surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vtkCamera.h>

namespace cw::views {

namespace {

// focusOn frames a sphere this many times the given radius about the spot, and never less than
// this share of the surface's size: a weak spot's search radius alone filled the view with a
// few millimetres of rod and nothing to say where on the shape they were.
constexpr double kFocusContext = 3.0;
constexpr double kFocusMinimumShare = 0.12;

}  // namespace

void SurfaceView::fillRay(PointerEvent& ev) const {
  vtkRenderer* r = d_->scene.renderer();
  vtkCamera* cam = r->GetActiveCamera();
  double fp[3], pos[3];
  cam->GetFocalPoint(fp);
  cam->GetPosition(pos);
  ev.viewDirection = (Eigen::Vector3d(fp[0], fp[1], fp[2]) - Eigen::Vector3d(pos[0], pos[1], pos[2])).normalized();
  const double dpr = renderScale();
  const double x = ev.widgetPos.x() * dpr, y = (height() - 1 - ev.widgetPos.y()) * dpr;
  Eigen::Vector3d ends[2];
  for (int k = 0; k < 2; ++k) {
    r->SetDisplayPoint(x, y, k);
    r->DisplayToWorld();
    const double* w = r->GetWorldPoint();
    ends[k] = Eigen::Vector3d(w[0], w[1], w[2]) / (w[3] != 0 ? w[3] : 1.0);
  }
  ev.rayOrigin = ends[0];
  const Eigen::Vector3d dir = ends[1] - ends[0];
  ev.rayDirection = dir.norm() > 0 ? Eigen::Vector3d(dir.normalized()) : ev.viewDirection;
}

double SurfaceView::pixelSize(const Eigen::Vector3d& world) const {
  vtkRenderer* r = d_->scene.renderer();
  r->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
  r->WorldToDisplay();
  double dp[3];
  r->GetDisplayPoint(dp);
  r->SetDisplayPoint(dp[0] + renderScale(), dp[1], dp[2]);
  r->DisplayToWorld();
  const double* w = r->GetWorldPoint();
  const Eigen::Vector3d moved = Eigen::Vector3d(w[0], w[1], w[2]) / (w[3] != 0 ? w[3] : 1.0);
  return (moved - world).norm();
}

void SurfaceView::resetCamera() {
  d_->scene.resetCamera();
  requestFrame();
  emit cameraChanged();
}

void SurfaceView::rotateCamera(double azimuthDegrees, double elevationDegrees) {
  vtkCamera* cam = d_->scene.renderer()->GetActiveCamera();
  cam->Azimuth(azimuthDegrees);
  cam->Elevation(elevationDegrees);
  cam->OrthogonalizeViewUp();
  d_->scene.renderer()->ResetCameraClippingRange();
  requestFrame();
  emit cameraChanged();
}

void SurfaceView::focusOn(const Eigen::Vector3d& point, double radius) {
  if (!(radius > 0) || !point.allFinite()) return;
  vtkCamera* cam = d_->scene.renderer()->GetActiveCamera();
  double pos[3], focal[3];
  cam->GetPosition(pos);
  cam->GetFocalPoint(focal);
  Eigen::Vector3d dir(pos[0] - focal[0], pos[1] - focal[1], pos[2] - focal[2]);
  if (dir.norm() == 0) dir = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d target = point;
  double frame = kFocusContext * radius;
  if (d_->surface) {
    // A spot off the surface (a virtual edge's midpoint cuts under a convex surface) would be
    // hidden behind it: look at the nearest surface point from outside, with some of the
    // surroundings in view so the designer sees where on the shape it is.
    const core::ClosestPoint cp = d_->surface->closestPoint(point);
    target = cp.position;
    const Eigen::Vector3d normal = d_->surface->evaluate(cp.point).normal;
    if (normal.allFinite() && normal.norm() > 0) dir = normal;
    frame = std::max(frame, kFocusMinimumShare * d_->surface->scale());
  }
  const double halfAngle = 0.5 * cam->GetViewAngle() * M_PI / 180.0;
  const Eigen::Vector3d eye = target + dir.normalized() * (frame / std::sin(halfAngle));
  cam->SetFocalPoint(target.data());
  cam->SetPosition(eye.data());
  double up[3];
  cam->GetViewUp(up);
  if (std::abs(Eigen::Vector3d(up[0], up[1], up[2]).normalized().dot(dir.normalized())) > 0.99)
    cam->SetViewUp(dir.unitOrthogonal().data());  // an up along the view direction is no up
  cam->OrthogonalizeViewUp();
  d_->scene.renderer()->ResetCameraClippingRange();
  requestFrame();
  emit cameraChanged();
}

Eigen::Vector3d SurfaceView::focalPoint() const {
  double f[3];
  d_->scene.renderer()->GetActiveCamera()->GetFocalPoint(f);
  return {f[0], f[1], f[2]};
}

SurfaceView::CameraPose SurfaceView::camera() const {
  vtkCamera* cam = d_->scene.renderer()->GetActiveCamera();
  CameraPose p;
  cam->GetPosition(p.position.data());
  cam->GetFocalPoint(p.focalPoint.data());
  cam->GetViewUp(p.viewUp.data());
  p.viewAngle = cam->GetViewAngle();
  return p;
}

core::CameraView SurfaceView::cameraView() const {
  const CameraPose p = camera();
  core::CameraView v;
  for (int i = 0; i < 3; ++i) {
    v.position[i] = p.position[i];
    v.focalPoint[i] = p.focalPoint[i];
    v.viewUp[i] = p.viewUp[i];
  }
  v.viewAngleDegrees = p.viewAngle;
  return v;
}

void SurfaceView::setCameraView(const core::CameraView& v) {
  CameraPose p;
  for (int i = 0; i < 3; ++i) {
    p.position[i] = v.position[i];
    p.focalPoint[i] = v.focalPoint[i];
    p.viewUp[i] = v.viewUp[i];
  }
  p.viewAngle = v.viewAngleDegrees;
  setCamera(p);
  emit cameraChanged();
}

void SurfaceView::setCamera(const CameraPose& pose) {
  vtkCamera* cam = d_->scene.renderer()->GetActiveCamera();
  cam->SetPosition(pose.position.data());
  cam->SetFocalPoint(pose.focalPoint.data());
  cam->SetViewUp(pose.viewUp.data());
  cam->SetViewAngle(pose.viewAngle);
  cam->OrthogonalizeViewUp();
  d_->scene.renderer()->ResetCameraClippingRange();
  requestFrame();
}

}  // namespace cw::views
