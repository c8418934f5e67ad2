// curvework-cli pack: deformable packing (seed paper, section 4.3) on any mesh or project.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/cli/pack_support.h"
#include "core/library/presets.h"
#include "core/mesh/mesh_import.h"
#include "core/project/starting_project.h"
#include "core/solver/pack_surface.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <cstdio>
#include <filesystem>

namespace cw::app::cli {

namespace {

/** The packed circles go into the project's library (as the Circle preset sampled with the
 *  packing's vertex count), so the designer who opens the project can place more like them;
 *  not twice when a packed project is packed again. */
void addPackedCurveToLibrary(core::CurveLibrary& library, int vertices) {
  core::LibraryCurve circle = core::makePreset("Circle");
  circle.sampleCount = vertices;
  for (const core::LibraryCurve& c : library.curves)
    if (c.closed == circle.closed && c.spline == circle.spline && c.controlPoints == circle.controlPoints &&
        c.sampleCount == circle.sampleCount)
      return;
  circle.name = library.uniqueName(circle.name);
  core::validateCurve(circle);  // the vertex count was checked by the packing: this cannot throw
  library.curves.push_back(std::move(circle));
}

}  // namespace

int runPack(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Deformable packing (seed paper, section 4.3) on the Loop limit surface of a mesh or a project's mesh: N "
      "circles, centred at points spread by farthest-point sampling with geodesic distances, started small and "
      "grown by the scale energy toward a target scale at which their flat areas sum to COVERAGE times the surface "
      "area, for ITERATIONS Newton steps. Lengths are fractions of the mesh's bounding-box diagonal. Writes a "
      "project with the mesh embedded and the packed network (a project's own curves are replaced; its library and "
      "parameters are kept), and the run's statistics as JSON.");
  parser.addPositionalArgument("input", "Mesh (.obj .off .ply .stl) or project (.cwk).");
  const core::PackSurfaceOptions defaults;
  const QCommandLineOption curves("curves", "Number of circles N (required).", "N");
  const QCommandLineOption iterations("iterations", "Newton steps (default 500).", "K", "500");
  const QCommandLineOption coverage("coverage", "Flat area of all circles over the surface area (default 1.5).", "C",
                                    "1.5");
  const QCommandLineOption vertices("vertices", "Vertices per circle (default 39: 79 DOFs).", "V", "39");
  const QCommandLineOption rod("rod-radius",
                               QString("Printed rod radius over the bounding-box diagonal; d_min is half of it "
                                       "(default %1).")
                                   .arg(defaults.rodRadius, 0, 'g', 4),
                               "F");
  const QCommandLineOption dmax(
      "d-max", QString("Barrier range over the bounding-box diagonal (default %1).").arg(defaults.dMax, 0, 'g', 4), "F");
  const QCommandLineOption out("out", "Project file to write (.cwk).", "result.cwk");
  const QCommandLineOption stats("stats", "Statistics file to write (JSON).", "stats.json");
  const QCommandLineOption repair = repairOption();
  parser.addOptions({curves, iterations, coverage, vertices, rod, dmax, out, stats, repair});
  if (int rc = parseOrExit(parser, "pack", args, 1, 1); rc >= 0) return rc;
  if (!parser.isSet(curves)) {
    std::fprintf(stderr, "curvework-cli pack: --curves N is required (see --help)\n");
    return 2;
  }
  core::PackSurfaceOptions o;
  double n = 0, it = o.iterations, v = o.vertices;
  std::string error;
  if (!readNumber(parser, curves, n, true, error) || !readNumber(parser, iterations, it, true, error) ||
      !readNumber(parser, coverage, o.coverage, false, error) || !readNumber(parser, vertices, v, true, error) ||
      !readNumber(parser, rod, o.rodRadius, false, error) || !readNumber(parser, dmax, o.dMax, false, error)) {
    std::fprintf(stderr, "curvework-cli pack: %s\n", error.c_str());
    return 2;
  }
  o.curves = int(n);
  o.iterations = int(it);
  o.vertices = int(v);
  try {
    const std::string input = parser.positionalArguments().first().toStdString();
    core::Project project = core::startingProject();  // a mesh starts a new project, with the presets
    if (std::filesystem::path(input).extension() == ".cwk") {
      project = core::loadProject(input);
    } else {
      core::MeshImportOptions options;
      options.repair = parser.isSet(repair);
      project.mesh = core::importMesh(input, options).mesh;
      project.meshSource = std::filesystem::path(input).filename().string();
    }
    const core::PackSurfaceResult r = core::packSurface(project.mesh, o);

    project.network = r.network;
    project.parameters.rodRadius = r.network.parameters().rodRadius;
    addPackedCurveToLibrary(project.library, o.vertices);
    if (parser.isSet(out)) core::saveProject(project, parser.value(out).toStdString());
    nlohmann::json j = packStatistics(r, o.curves);
    j["rejected_steps"] = r.rejectedSteps;
    j["converged"] = r.converged;
    j["target_scale"] = r.targetScale;
    j["surface_area"] = r.surfaceArea;
    j["rod_radius"] = r.network.parameters().rodRadius;
    j["d_max"] = r.network.parameters().dMax;
    if (parser.isSet(stats)) core::writeFileAtomically(parser.value(stats).toStdString(), j.dump(1) + "\n");
    printPackSummary("pack", r, o.curves);
    return 0;
  } catch (const core::InputError& e) {
    return fail("pack", e.what());
  }
}

}  // namespace cw::app::cli
