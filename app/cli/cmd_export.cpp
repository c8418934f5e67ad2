// curvework-cli export: the project's network as one printable solid (seed paper, section
// 5.3), with the printability report.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/cli/load_surface.h"
#include "core/fabrication/fabrication.h"
#include "core/fabrication/printability_json.h"
#include "core/fabrication/solid_io.h"
#include "core/surface/limit_surface.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"
#include "views/offscreen_render.h"
#include "views/solid_preview.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace cw::app::cli {
namespace {

struct ExportOptions {
  QCommandLineOption out{"out", "The solid: .stl (binary), .obj, .ply or .3mf, in millimetres (repeatable: one "
                              "solid, several files).", "FILE"};
  QCommandLineOption size{"size", "Printed size: the surface's bounding-box diagonal in mm (default: the project's "
                                  "model_size_mm).", "MM"};
  QCommandLineOption radius{"radius", "Rod radius in mm (default: the project's rod radius at the printed size).", "MM"};
  QCommandLineOption curveRadius{"curve-radius", "One curve's radius, as INDEX:MM (repeatable).", "I:MM"};
  QCommandLineOption voxel{"voxel", "Voxel size in mm (default: the smallest radius / 5).", "MM"};
  QCommandLineOption adaptivity{"adaptivity", "Mesh adaptivity in [0, 1] (default 0: uniform triangles).", "A"};
  QCommandLineOption minFeature{"min-feature", "The printer's minimum feature size in mm (default 0.8).", "MM"};
  QCommandLineOption gap{"gap", "Unconnected tubes closer than their diameter plus this many mm are near misses "
                                "(default 0.5).", "MM"};
  QCommandLineOption mainPart{"main-part-only", "Write only the largest part: loose parts would fall out of the print."};
  QCommandLineOption threads{"threads", "Threads (default: all cores).", "N"};
  QCommandLineOption report{"report", "Write the printability report (JSON) here.", "FILE"};
  QCommandLineOption render{"render", "Also render the solid to this PNG (needs an X display).", "FILE"};
  QCommandLineOption repair = repairOption();

  void add(QCommandLineParser& p) {
    p.addOptions({out, size, radius, curveRadius, voxel, adaptivity, minFeature, gap, mainPart, threads, report, render, repair});
  }
};

/** "" or the usage error. */
std::string number(const QCommandLineParser& p, const QCommandLineOption& o, double& out) {
  if (!p.isSet(o)) return "";
  bool ok = false;
  out = p.value(o).toDouble(&ok);
  return ok ? "" : "--" + o.names().first().toStdString() + " must be a number";
}

std::string readOptions(const QCommandLineParser& p, const ExportOptions& e, core::FabricationOptions& o) {
  for (const auto& [option, target] :
       {std::pair{&e.size, &o.modelSizeMm}, {&e.radius, &o.rodRadiusMm}, {&e.voxel, &o.voxelMm},
        {&e.adaptivity, &o.adaptivity}, {&e.minFeature, &o.minFeatureMm}, {&e.gap, &o.gapMm}})
    if (std::string error = number(p, *option, *target); !error.empty()) return error;
  for (const QString& v : p.values(e.curveRadius)) {
    const QStringList parts = v.split(':');
    bool okIndex = false, okRadius = false;
    const int index = parts.size() == 2 ? parts[0].toInt(&okIndex) : 0;
    const double r = parts.size() == 2 ? parts[1].toDouble(&okRadius) : 0.0;
    if (!okIndex || !okRadius) return "--curve-radius takes INDEX:MM, got '" + v.toStdString() + "'";
    o.curveRadiusMm[index] = r;
  }
  o.mainPartOnly = p.isSet(e.mainPart);
  if (p.isSet(e.threads)) {
    bool ok = false;
    o.threads = p.value(e.threads).toInt(&ok);
    if (!ok || o.threads < 1) return "--threads must be a positive integer";
  }
  return "";
}

/** A value given explicitly must be usable: 0 would silently mean "the default". Bad input
 *  (exit 1), not bad usage. */
void checkGivenValues(const QCommandLineParser& p, const ExportOptions& e, const core::FabricationOptions& o) {
  auto positive = [&](const QCommandLineOption& option, double value, const char* what) {
    if (p.isSet(option) && !(value > 0))
      throw core::InputError(std::string(what) + " must be positive (got " + p.value(option).toStdString() + ")");
  };
  positive(e.size, o.modelSizeMm, "the printed size");
  positive(e.radius, o.rodRadiusMm, "the rod radius");
  positive(e.voxel, o.voxelMm, "the voxel size");
}

/** Refuses a path that cannot be written before the long work starts. */
void checkOutputPath(const std::string& path) {
  if (!core::solidFormatFor(path))
    throw core::InputError("'" + path + "': unknown extension (use .stl, .obj, .ply or .3mf)");
  const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(parent)) throw core::InputError("cannot write '" + path + "': no folder " + parent.string());
  if (std::filesystem::is_directory(path)) throw core::InputError("cannot write '" + path + "': it is a folder");
}

void printHeadline(const std::vector<std::string>& paths, const core::PrintabilityReport& r, double seconds) {
  const Eigen::Vector3d size = r.boxMax - r.boxMin;
  std::string files;
  for (const std::string& p : paths) files += (files.empty() ? "" : ", ") + p;
  std::printf("wrote %s: %zu triangles, %.1f x %.1f x %.1f mm, %.1f mm^3, %zu part(s), %zu near miss(es), "
              "voxel %.3g mm (%.1f s)\n",
              files.c_str(), r.triangles, size.x(), size.y(), size.z(), r.volume, r.parts.size(), r.nearMisses.size(),
              r.voxel, seconds);
  for (const std::string& w : r.warnings) std::printf("warning: %s\n", w.c_str());
}

}  // namespace

int runExport(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Exports the project's curve network as one watertight solid for printing: each curve swept with a round "
      "tube, joined at its connections, checked (closed, manifold, outward, not self-intersecting) before it is "
      "written. Prints the report's headline; --report writes it all.");
  parser.addPositionalArgument("project", "A .cwk project with a network.");
  ExportOptions e;
  e.add(parser);
  if (int rc = parseOrExit(parser, "export", args, 1, 1); rc >= 0) return rc;
  core::FabricationOptions options;
  if (std::string error = readOptions(parser, e, options); !error.empty()) return usageError("export", error);
  if (!parser.isSet(e.out)) return usageError("export", "--out FILE is required");
  std::vector<std::string> outs;
  for (const QString& o : parser.values(e.out)) outs.push_back(o.toStdString());
  try {
    const auto start = std::chrono::steady_clock::now();
    checkGivenValues(parser, e, options);
    for (const std::string& out : outs) checkOutputPath(out);
    if (parser.isSet(e.render) && !views::displayAvailable())
      throw core::InputError("--render needs an X display; run under 'xvfb-run -a curvework-cli export ...'");
    const LoadedSurface loaded = loadSurface(parser.positionalArguments().first().toStdString(), parser.isSet(e.repair));
    core::validateParameters(loaded.parameters);
    const core::LimitSurface surface(loaded.mesh);
    const core::LimitSurfaceEmbedding embedding(surface);
    const auto result = core::fabricateSolid(loaded.network, embedding, loaded.parameters, options);
    for (const std::string& out : outs) core::writeSolid(result->solid, out);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (parser.isSet(e.report)) {
      nlohmann::json j = core::printabilityJson(result->report, result->check);
      j["file"] = outs.front();
      j["files"] = outs;
      j["format"] = core::solidFormatName(*core::solidFormatFor(outs.front()));
      j["seconds"] = seconds;
      core::writeFileAtomically(parser.value(e.report).toStdString(), j.dump(1) + "\n");
    }
    if (parser.isSet(e.render)) {
      views::RenderContent content;
      content.solid = views::SolidPreview::make(result->solid, 1.0 / result->report.millimetresPerUnit);
      views::renderToPng(surface, {}, parser.value(e.render).toStdString(), content);
    }
    printHeadline(outs, result->report, seconds);
    return 0;
  } catch (const std::exception& ex) {
    return fail("export", ex.what());
  }
}

}  // namespace cw::app::cli
