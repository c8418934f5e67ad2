#include "views/solid_preview.h"

#include "core/fabrication/solid_mesh.h"
#include "views/solid_preview_data.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

namespace cw::views {

SolidPreview::SolidPreview() : d_(std::make_unique<Data>()) {}
SolidPreview::~SolidPreview() = default;

std::size_t SolidPreview::triangleCount() const { return d_->triangles; }

std::shared_ptr<const SolidPreview> SolidPreview::make(const core::SolidMesh& mesh, double scale) {
  std::shared_ptr<SolidPreview> out(new SolidPreview);
  const auto n = static_cast<vtkIdType>(mesh.vertices.size());
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(n);
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (vtkIdType i = 0; i < n; ++i) {
    const Eigen::Vector3d p = scale * mesh.vertices[static_cast<std::size_t>(i)];
    points->SetPoint(i, p.x(), p.y(), p.z());
  }
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->AllocateExact(static_cast<vtkIdType>(mesh.triangles.size()), 3 * static_cast<vtkIdType>(mesh.triangles.size()));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    cells->InsertNextCell(3, ids);
    // Area-weighted face normals summed at the corners: smooth shading of the fine mesh.
    const Eigen::Vector3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    const Eigen::Vector3d fn = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) normals[static_cast<std::size_t>(t[k])] += fn;
  }
  auto normalArray = vtkSmartPointer<vtkFloatArray>::New();
  normalArray->SetNumberOfComponents(3);
  normalArray->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i) {
    const Eigen::Vector3d u = normals[static_cast<std::size_t>(i)].normalized();
    normalArray->SetTuple3(i, u.x(), u.y(), u.z());
  }
  out->d_->poly = vtkSmartPointer<vtkPolyData>::New();
  out->d_->poly->SetPoints(points);
  out->d_->poly->SetPolys(cells);
  out->d_->poly->GetPointData()->SetNormals(normalArray);
  out->d_->triangles = mesh.triangles.size();
  return out;
}

}  // namespace cw::views
