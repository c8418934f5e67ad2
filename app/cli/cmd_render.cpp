#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/cli/load_surface.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "views/offscreen_render.h"

#include <QRegularExpression>

namespace cw::app::cli {

int runRender(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription("Renders a mesh or project to a PNG, as the 3D view shows it. Needs an X "
                                   "display: on a headless machine run it under 'xvfb-run -a'.");
  parser.addPositionalArgument("file", "Mesh or project file.");
  const QCommandLineOption out("out", "PNG file to write.", "view.png");
  const QCommandLineOption size("size", "Image size WIDTHxHEIGHT (default 1280x960).", "WxH", "1280x960");
  const QCommandLineOption control("control-mesh", "Also draw the control mesh as a wireframe.");
  const QCommandLineOption repair = repairOption();
  parser.addOptions({out, size, control, repair});
  if (int rc = parseOrExit(parser, "render", args, 1, 1); rc >= 0) return rc;
  if (!parser.isSet(out)) return fail("render", "--out FILE.png is required");
  const auto m = QRegularExpression("^(\\d+)x(\\d+)$").match(parser.value(size));
  if (!m.hasMatch()) return fail("render", "--size must look like 1280x960");
  try {
    const LoadedSurface s = loadSurface(parser.positionalArguments().first().toStdString(), parser.isSet(repair));
    views::RenderOptions o;
    o.width = m.captured(1).toInt();
    o.height = m.captured(2).toInt();
    o.subdivisionLevel = s.parameters.displaySubdivisionLevel;
    o.showControlMesh = parser.isSet(control);
    const core::LimitSurface surface(s.mesh);
    views::RenderContent content;
    if (s.network.curveCount() > 0)
      content.network = views::makeNetworkDisplay(s.network, surface, {}, s.network.parameters().rodRadius);
    views::renderToPng(surface, o, parser.value(out).toStdString(), content);
    return 0;
  } catch (const core::InputError& e) {
    return fail("render", e.what());
  }
}

}  // namespace cw::app::cli
