// curvework-cli demo: the whole main job on the bundled bunny, end to end, as a script of the
// other commands: pack, render, analyse, export.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/resource_paths.h"
#include "core/project/info_report.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"
#include "views/offscreen_render.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

namespace cw::app::cli {
namespace {

/** The demo's sizes: a hundred circles, printed at 80 mm with 0.8 mm rods. */
constexpr const char* kCircles = "100";
constexpr const char* kIterations = "1000";
/** The packing stops once its energy falls by less than this share over 10 iterations. */
constexpr const char* kSettled = "1e-3";
constexpr const char* kPrintedSizeMm = "80";
constexpr const char* kRodRadiusMm = "0.4";

struct Step {
  const char* name;
  const char* what;
  std::function<int()> run;
};

}  // namespace

int runDemo(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "The main job on the bundled bunny, end to end, into DIR: packs 100 circles (bunny-pack.cwk, "
      "pack-stats.json, render.png), analyses the network (analysis.json, heatmap.png), and exports its main "
      "part as a printable solid at 80 mm with 0.8 mm rods (bunny.stl, bunny.3mf, print-report.json, solid.png). "
      "Prints each step's time. Needs an X display for the renders (xvfb-run -a).");
  const QCommandLineOption out("out", "Folder to write into (created if missing).", "DIR");
  parser.addOption(out);
  if (int rc = parseOrExit(parser, "demo", args, 0, 0); rc >= 0) return rc;
  if (!parser.isSet(out)) return fail("demo", "--out DIR is required");
  const std::filesystem::path dir = parser.value(out).toStdString();
  auto file = [&](const char* name) { return QString::fromStdString((dir / name).string()); };
  try {
    if (!views::displayAvailable())
      throw core::InputError("the demo renders pictures and needs an X display: run 'xvfb-run -a curvework-cli demo ...'");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir)) throw core::InputError("cannot create folder " + dir.string());
    const QString bunny = QString::fromStdString(sampleMesh("bunny.obj"));
    const QString project = file("bunny-pack.cwk");
    const std::vector<Step> steps{
        {"info", "facts about the bundled bunny", [&] {
           core::writeFileAtomically(file("info.json").toStdString(), core::fileInfoJson(bunny.toStdString()).dump(2) + "\n");
           return 0;
         }},
        {"pack", "100 circles grown on the bunny", [&] {
           return runPack({bunny, "--curves", kCircles, "--iterations", kIterations, "--until", kSettled, "--out",
                           project, "--stats", file("pack-stats.json")});
         }},
        {"render", "the packed network", [&] { return runRender({project, "--out", file("render.png")}); }},
        {"analyze", "modes, weak spots and their heatmap", [&] {
           return runAnalyze({project, "--out", file("analysis.json"), "--heatmap", file("heatmap.png")});
         }},
        {"export", "the main part as one printable solid, STL and 3MF", [&] {
           return runExport({project, "--size", kPrintedSizeMm, "--radius", kRodRadiusMm, "--main-part-only", "--out",
                             file("bunny.stl"), "--out", file("bunny.3mf"), "--report", file("print-report.json"),
                             "--render", file("solid.png")});
         }},
    };
    std::vector<double> seconds;
    for (const Step& s : steps) {
      const auto t0 = std::chrono::steady_clock::now();
      if (const int rc = s.run(); rc != 0) return fail("demo", std::string("step '") + s.name + "' failed");
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("demo: done in %s\n", dir.string().c_str());
    for (std::size_t i = 0; i < steps.size(); ++i)
      std::printf("  %-8s %6.1f s  %s\n", steps[i].name, seconds[i], steps[i].what);
    return 0;
  } catch (const std::exception& e) {
    return fail("demo", e.what());
  }
}

}  // namespace cw::app::cli
