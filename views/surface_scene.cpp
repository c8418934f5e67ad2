#include "views/surface_scene.h"

#include "core/surface/limit_surface.h"

#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

namespace cw::views {
namespace {

vtkSmartPointer<vtkPolyData> toPolyData(const core::ControlMesh& m) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(m.vertexCount());
  for (int i = 0; i < m.vertexCount(); ++i) points->SetPoint(i, m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  for (int f = 0; f < m.faceCount(); ++f) {
    const vtkIdType ids[3] = {m.faces(f, 0), m.faces(f, 1), m.faces(f, 2)};
    cells->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
  return poly;
}

}  // namespace

SurfaceScene::SurfaceScene() {
  // A soft vertical gradient reads as "workspace" and keeps silhouettes visible.
  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(0.20, 0.22, 0.25);
  renderer_->SetBackground2(0.42, 0.45, 0.50);
  surface_->GetProperty()->SetColor(0.86, 0.80, 0.70);
  surface_->GetProperty()->SetSpecular(0.25);
  surface_->GetProperty()->SetSpecularPower(30);
  wireframe_->GetProperty()->SetRepresentationToWireframe();
  wireframe_->GetProperty()->SetColor(0.15, 0.25, 0.45);
  wireframe_->GetProperty()->SetLineWidth(1.0);
  wireframe_->GetProperty()->LightingOff();
  wireframe_->VisibilityOff();
  wireframe_->PickableOff();
  renderer_->AddActor(surface_);
  renderer_->AddActor(wireframe_);
}

void SurfaceScene::setMesh(const core::ControlMesh& control, int level) {
  hasSurface_ = !control.empty();
  surface_->SetVisibility(hasSurface_);
  if (!hasSurface_) {
    wireframe_->VisibilityOff();
    return;
  }
  // The limit surface itself, with its exact normals (no normals filter needed).
  const core::LimitTessellation t = core::LimitSurface(control).tessellate(level);
  vtkSmartPointer<vtkPolyData> limit = toPolyData(core::ControlMesh{t.positions, t.triangles});
  vtkNew<vtkDoubleArray> normals;
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(t.normals.rows());
  for (Eigen::Index v = 0; v < t.normals.rows(); ++v) normals->SetTuple3(v, t.normals(v, 0), t.normals(v, 1), t.normals(v, 2));
  limit->GetPointData()->SetNormals(normals);
  vtkNew<vtkPolyDataMapper> surfaceMapper;
  surfaceMapper->SetInputData(limit);
  surface_->SetMapper(surfaceMapper);

  vtkNew<vtkPolyDataMapper> wireMapper;
  wireMapper->SetInputData(toPolyData(control));
  wireMapper->SetResolveCoincidentTopologyToPolygonOffset();
  wireframe_->SetMapper(wireMapper);
}

void SurfaceScene::setControlMeshVisible(bool visible) { wireframe_->SetVisibility(visible && hasSurface_); }

bool SurfaceScene::controlMeshVisible() const { return wireframe_->GetVisibility() != 0; }

void SurfaceScene::resetCamera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(1.0, 0.8, 1.6);
  cam->SetViewUp(0, 1, 0);
  renderer_->ResetCamera();
  cam->Zoom(1.15);
}

}  // namespace cw::views
