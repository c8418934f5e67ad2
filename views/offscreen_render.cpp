#include "views/offscreen_render.h"

#include "core/util/input_error.h"
#include "views/surface_scene.h"

#include <cstdlib>
#include <filesystem>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

namespace cw::views {

bool displayAvailable() {
  const char* display = std::getenv("DISPLAY");
  return display != nullptr && *display != '\0';
}

void renderToPng(const core::LimitSurface& surface, const RenderOptions& options, const std::string& path,
                 const RenderContent& content) {
  if (!displayAvailable())
    throw core::InputError("rendering needs an X display (VTK renders through GLX); run under "
                           "'xvfb-run -a curvework-cli render ...'");
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192)
    throw core::InputError("image size must be between 16x16 and 8192x8192");
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw core::InputError("cannot write " + path + ": folder " + parent.string() + " does not exist");

  SurfaceScene scene;
  scene.setSurface(&surface, options.subdivisionLevel);
  scene.setControlMeshVisible(options.showControlMesh);
  scene.setNetwork(content.network);
  if (!content.heatmap.empty()) scene.setVirtualEdges(content.heatmap, content.heatLo, content.heatHi);
  if (content.solid) {
    scene.setSolid(content.solid);
    scene.setSolidShown(true);
  }
  scene.resetCamera();
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(options.width, options.height);
  window->AddRenderer(scene.renderer());
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->Update();
  // Write next to the target, then rename: a failed render never leaves a half-written PNG.
  const std::string tmp = path + ".partial.png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::error_code ec;
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(tmp, ec)) {
    std::filesystem::remove(tmp, ec);
    throw core::InputError("cannot write " + path);
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw core::InputError("cannot write " + path + ": " + ec.message());
}

}  // namespace cw::views
