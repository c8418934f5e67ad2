#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/resource_paths.h"
#include "core/mesh/mesh_import.h"
#include "core/project/info_report.h"
#include "core/surface/limit_surface.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"
#include "views/offscreen_render.h"

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

namespace cw::app::cli {

int runDemo(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription("Runs the headless main job on the bundled bunny: writes info.json and "
                                   "render.png into DIR. Needs an X display for the render (xvfb-run -a).");
  const QCommandLineOption out("out", "Folder to write into (created if missing).", "DIR");
  parser.addOption(out);
  if (int rc = parseOrExit(parser, "demo", args, 0, 0); rc >= 0) return rc;
  if (!parser.isSet(out)) return fail("demo", "--out DIR is required");
  const std::filesystem::path dir = parser.value(out).toStdString();
  try {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir)) throw core::InputError("cannot create folder " + dir.string());
    const std::string bunny = sampleMesh("bunny.obj");
    core::writeFileAtomically((dir / "info.json").string(), core::fileInfoJson(bunny).dump(2) + "\n");
    views::renderToPng(core::LimitSurface(core::importMesh(bunny).mesh), {}, (dir / "render.png").string());
    std::cout << "wrote " << (dir / "info.json").string() << " and " << (dir / "render.png").string() << "\n";
    return 0;
  } catch (const core::InputError& e) {
    return fail("demo", e.what());
  }
}

}  // namespace cw::app::cli
