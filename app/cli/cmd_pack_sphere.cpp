#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/cli/pack_support.h"
#include "core/project/project.h"
#include "core/solver/pack_sphere.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <cstdio>

namespace cw::app::cli {

int runPackSphere(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "The circle-packing experiment of the seed paper's section 6.1 (Table 1): N circles of 39 vertices, spread "
      "evenly over the Loop limit surface of an icosphere, grown by the scale energy toward a target scale at which "
      "their flat areas sum to COVERAGE times the surface area, for ITERATIONS Newton steps. Writes the result as a "
      "project and the run's statistics as JSON.");
  const QCommandLineOption curves("curves", "Number of circles N (required).", "N");
  const QCommandLineOption iterations("iterations", "Newton steps (default 500).", "K", "500");
  const QCommandLineOption coverage("coverage", "Flat area of all circles over the surface area (default 1.5).", "C",
                                    "1.5");
  const QCommandLineOption vertices("vertices", "Vertices per circle (default 39: 79 DOFs).", "V", "39");
  const QCommandLineOption level("mesh-level", "Icosphere subdivision of the control mesh (default 3).", "L", "3");
  const QCommandLineOption rod("rod-radius", "Printed rod radius; d_min is half of it (default 0.01).", "R", "0.01");
  const QCommandLineOption dmax("d-max", "Barrier range d_max (default 0.02).", "D", "0.02");
  const QCommandLineOption hessian(
      "hessian",
      "The Newton step's model of the surface term: 'projected' (the default, for any surface: projected per vertex "
      "onto its positive part) or 'surface-exact' (kept whole, as the seed paper's solver does; the regulariser "
      "answers where it is indefinite).",
      "MODEL", "projected");
  const QCommandLineOption out("out", "Project file to write (.cwk).", "result.cwk");
  const QCommandLineOption stats("stats", "Statistics file to write (JSON).", "stats.json");
  parser.addOptions({curves, iterations, coverage, vertices, level, rod, dmax, hessian, out, stats});
  if (int rc = parseOrExit(parser, "pack-sphere", args, 0, 0); rc >= 0) return rc;
  if (!parser.isSet(curves)) {
    std::fprintf(stderr, "curvework-cli pack-sphere: --curves N is required (see --help)\n");
    return 2;
  }
  core::PackSphereOptions o;
  double n = 0, it = o.iterations, v = o.vertices, lv = o.meshLevel;
  std::string error;
  if (!readNumber(parser, curves, n, true, error) || !readNumber(parser, iterations, it, true, error) ||
      !readNumber(parser, coverage, o.coverage, false, error) || !readNumber(parser, vertices, v, true, error) ||
      !readNumber(parser, level, lv, true, error) || !readNumber(parser, rod, o.rodRadius, false, error) ||
      !readNumber(parser, dmax, o.dMax, false, error)) {
    std::fprintf(stderr, "curvework-cli pack-sphere: %s\n", error.c_str());
    return 2;
  }
  if (parser.value(hessian) == "surface-exact") {
    o.hessianModel = core::HessianModel::SpringsGaussNewton;
  } else if (parser.value(hessian) != "projected") {
    std::fprintf(stderr, "curvework-cli pack-sphere: --hessian must be 'projected' or 'surface-exact', not '%s'\n",
                 qPrintable(parser.value(hessian)));
    return 2;
  }
  o.curves = int(n);
  o.iterations = int(it);
  o.vertices = int(v);
  o.meshLevel = int(lv);
  try {
    {
      core::NetworkParameters p;  // the solver's own checks, before the long run
      p.rodRadius = o.rodRadius;
      p.dMax = o.dMax;
      core::validateNetworkParameters(p);
    }
    const core::PackSphereResult r = core::packSphere(o);

    if (parser.isSet(out)) {
      core::Project project;
      project.meshSource = "icosphere level " + std::to_string(o.meshLevel);
      project.mesh = r.mesh;
      project.parameters.rodRadius = o.rodRadius;
      project.network = r.network;
      core::saveProject(project, parser.value(out).toStdString());
    }
    if (parser.isSet(stats))
      core::writeFileAtomically(parser.value(stats).toStdString(), packStatistics(r, o.curves).dump(1) + "\n");
    printPackSummary("pack-sphere", r, o.curves);
    return 0;
  } catch (const core::InputError& e) {
    return fail("pack-sphere", e.what());
  }
}

}  // namespace cw::app::cli
