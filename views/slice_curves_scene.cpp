// The slice curves of Slice Analogies over the surface: what each slice was and what the
// analogy makes of it, shown before the surface is changed.
#include "views/surface_scene.h"

#include <vtkActor.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

namespace cw::views {
namespace {

constexpr double kBeforeColour[3] = {0.95, 0.95, 0.95};
constexpr double kAfterColour[3] = {0.85, 0.05, 0.45};
constexpr double kBeforeWidth = 1.5, kAfterWidth = 3.0;

}  // namespace

void SurfaceScene::setSliceCurves(const std::vector<std::vector<Eigen::Vector3d>>& before,
                                  const std::vector<std::vector<Eigen::Vector3d>>& after) {
  if (!sliceActorsAdded_) {
    for (vtkActor* a : {slicesBefore_.GetPointer(), slicesAfter_.GetPointer()}) {
      a->PickableOff();
      a->GetProperty()->LightingOff();
      renderer_->AddActor(a);
    }
    slicesBefore_->GetProperty()->SetColor(kBeforeColour[0], kBeforeColour[1], kBeforeColour[2]);
    slicesBefore_->GetProperty()->SetLineWidth(kBeforeWidth);
    slicesAfter_->GetProperty()->SetColor(kAfterColour[0], kAfterColour[1], kAfterColour[2]);
    slicesAfter_->GetProperty()->SetLineWidth(kAfterWidth);
    sliceActorsAdded_ = true;
  }
  slicesBefore_->SetVisibility(!before.empty());
  slicesAfter_->SetVisibility(!after.empty());
  if (!before.empty()) slicesBefore_->SetMapper(linesMapper(before));
  if (!after.empty()) slicesAfter_->SetMapper(linesMapper(after));
  sliceCurves_ = static_cast<int>(std::max(before.size(), after.size()));
}

}  // namespace cw::views
