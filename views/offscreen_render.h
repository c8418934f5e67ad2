#pragma once
#include "core/mesh/control_mesh.h"
#include "views/network_display.h"

#include <string>

namespace cw::core { class LimitSurface; }

namespace cw::views {

struct RenderOptions {
  int width = 1280;
  int height = 960;
  int subdivisionLevel = 3;
  bool showControlMesh = false;
};

/** True when an X display is available (Debian's VTK renders through GLX only). */
bool displayAvailable();

/** Renders the surface as the 3D view shows it into a PNG, without opening a window.
 *  Throws core::InputError when there is no display or the file cannot be written. */
void renderToPng(const core::LimitSurface& surface, const RenderOptions& options, const std::string& path,
                 const NetworkDisplay& network = {});

}  // namespace cw::views
