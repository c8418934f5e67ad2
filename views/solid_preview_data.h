#pragma once
// Internal to views/: VTK types appear here.
#include "views/solid_preview.h"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace cw::views {

struct SolidPreview::Data {
  vtkSmartPointer<vtkPolyData> poly;
  std::size_t triangles = 0;
};

}  // namespace cw::views
