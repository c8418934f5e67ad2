#pragma once
#include "core/mesh/control_mesh.h"
#include "views/network_display.h"
#include "views/scored_segment.h"

#include <memory>
#include <string>

namespace cw::core { class LimitSurface; }

namespace cw::views {

class SolidPreview;

struct RenderOptions {
  int width = 1280;
  int height = 960;
  int subdivisionLevel = 3;
  bool showControlMesh = false;
};

/** True when an X display is available (Debian's VTK renders through GLX only). */
bool displayAvailable();

/** What a render shows besides the surface, as the 3D view would. */
struct RenderContent {
  NetworkDisplay network;
  std::vector<ScoredSegment> heatmap;  ///< the analysis's virtual edges, coloured over [heatLo, heatHi]
  double heatLo = 0.0, heatHi = 1.0;
  std::shared_ptr<const SolidPreview> solid;  ///< the printable solid, shown instead of surface and tubes
};

/** Renders the surface as the 3D view shows it into a PNG, without opening a window.
 *  Throws core::InputError when there is no display or the file cannot be written. */
void renderToPng(const core::LimitSurface& surface, const RenderOptions& options, const std::string& path,
                 const RenderContent& content = {});

}  // namespace cw::views
