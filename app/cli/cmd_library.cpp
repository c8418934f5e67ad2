// curvework-cli library: build and inspect curve libraries in scripts.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "core/library/curve_library.h"
#include "core/library/presets.h"
#include "core/library/svg_io.h"
#include "core/project/project.h"
#include "core/util/input_error.h"

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

namespace cw::app::cli {
namespace {

constexpr const char* kUsage =
    "usage: curvework-cli library <action> [options]\n\n"
    "actions:\n"
    "  import-svg FILE.svg --out LIB.cwlib   the paths of an SVG file as a curve library\n"
    "  list LIB.cwlib|PROJECT.cwk            JSON: every curve's name, closed, spline, sample count, control points\n"
    "  presets --out LIB.cwlib               the built-in curves as a library\n\n"
    "'curvework-cli library <action> --help' describes each one.\n";

int save(const core::CurveLibrary& lib, const QString& out) {
  core::saveLibrary(lib, out.toStdString());
  std::cout << "wrote " << out.toStdString() << ": " << lib.size() << " curve(s)\n";
  return 0;
}

int importSvg(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Imports the paths and shapes of an SVG file as library curves (one per path; transforms applied; "
      "normalised to unit size) and writes them as a .cwlib file.");
  parser.addPositionalArgument("file", "SVG file.");
  const QCommandLineOption out("out", "Library file to write.", "LIB.cwlib");
  const QCommandLineOption strict("strict", "Refuse the whole file when a path's data is malformed (by default a "
                                            "path keeps what comes before the error, as browsers draw it, with a warning).");
  parser.addOptions({out, strict});
  if (int rc = parseOrExit(parser, "library import-svg", args, 1, 1); rc >= 0) return rc;
  if (!parser.isSet(out)) return fail("library import-svg", "--out LIB.cwlib is required");
  core::CurveLibrary lib;
  std::vector<std::string> warnings;
  core::SvgImportOptions options;
  options.strict = parser.isSet(strict);
  options.warnings = &warnings;
  const auto curves = core::importSvg(parser.positionalArguments().first().toStdString(), options);
  for (const std::string& w : warnings) std::fprintf(stderr, "curvework-cli library import-svg: warning: %s\n", w.c_str());
  for (auto c : curves) {
    c.name = lib.uniqueName(c.name);
    lib.curves.push_back(std::move(c));
  }
  return save(lib, parser.value(out));
}

int list(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Prints the curves of a library (.cwlib) or of a project's embedded library (.cwk) as JSON: "
      "{\"file\", \"curves\": [{\"name\", \"closed\", \"spline\", \"sample_count\", \"control_points\"}]}.");
  parser.addPositionalArgument("file", "Library or project file.");
  if (int rc = parseOrExit(parser, "library list", args, 1, 1); rc >= 0) return rc;
  const std::string path = parser.positionalArguments().first().toStdString();
  const std::string ext = std::filesystem::path(path).extension().string();
  core::CurveLibrary lib;
  if (ext == ".cwk") lib = core::loadProject(path).library;
  else if (ext == ".cwlib") lib = core::loadLibrary(path);
  else throw core::InputError(path + ": expected a .cwlib library or a .cwk project");
  nlohmann::json j = {{"file", std::filesystem::path(path).filename().string()}};
  j["curves"] = core::libraryToJson(lib)["curves"];
  std::cout << j.dump(2) << "\n";
  return 0;
}

int presets(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription("Writes the built-in curves (circle, ellipse, Euler spiral, S-scroll, "
                                   "teardrop, heart, milk bottle, rose, wave, zig-zag leaf) as a .cwlib file.");
  const QCommandLineOption out("out", "Library file to write.", "LIB.cwlib");
  parser.addOption(out);
  if (int rc = parseOrExit(parser, "library presets", args, 0, 0); rc >= 0) return rc;
  if (!parser.isSet(out)) return fail("library presets", "--out LIB.cwlib is required");
  core::CurveLibrary lib;
  lib.curves = core::allPresets();
  return save(lib, parser.value(out));
}

}  // namespace

int runLibrary(const QStringList& args) {
  const QString action = args.isEmpty() ? QString() : args.first();
  if (action.isEmpty() || action == "--help" || action == "-h") {
    std::fputs(kUsage, action.isEmpty() ? stderr : stdout);
    return action.isEmpty() ? 2 : 0;
  }
  const QStringList rest = args.mid(1);
  try {
    if (action == "import-svg") return importSvg(rest);
    if (action == "list") return list(rest);
    if (action == "presets") return presets(rest);
  } catch (const core::InputError& e) {
    return fail("library " + action.toStdString(), e.what());
  }
  std::fprintf(stderr, "curvework-cli library: unknown action '%s'\n%s", qPrintable(action), kUsage);
  return 2;
}

}  // namespace cw::app::cli
