#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "core/project/project.h"
#include "core/solver/pack_sphere.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>

namespace cw::app::cli {
namespace {

// Parses option `o` as a number (integer if asked); false and a message on failure.
bool read(const QCommandLineParser& p, const QCommandLineOption& o, double& out, bool integer, std::string& error) {
  if (!p.isSet(o)) return true;
  bool ok = false;
  const double v = integer ? double(p.value(o).toInt(&ok)) : p.value(o).toDouble(&ok);
  if (!ok) {
    error = "--" + o.names().first().toStdString() + " must be " + (integer ? "an integer" : "a number");
    return false;
  }
  out = v;
  return true;
}

}  // namespace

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
  const QCommandLineOption out("out", "Project file to write (.cwk).", "result.cwk");
  const QCommandLineOption stats("stats", "Statistics file to write (JSON).", "stats.json");
  parser.addOptions({curves, iterations, coverage, vertices, level, rod, dmax, out, stats});
  if (int rc = parseOrExit(parser, "pack-sphere", args, 0, 0); rc >= 0) return rc;
  if (!parser.isSet(curves)) {
    std::fprintf(stderr, "curvework-cli pack-sphere: --curves N is required (see --help)\n");
    return 2;
  }
  core::PackSphereOptions o;
  double n = 0, it = o.iterations, v = o.vertices, lv = o.meshLevel;
  std::string error;
  if (!read(parser, curves, n, true, error) || !read(parser, iterations, it, true, error) ||
      !read(parser, coverage, o.coverage, false, error) || !read(parser, vertices, v, true, error) ||
      !read(parser, level, lv, true, error) || !read(parser, rod, o.rodRadius, false, error) ||
      !read(parser, dmax, o.dMax, false, error)) {
    std::fprintf(stderr, "curvework-cli pack-sphere: %s\n", error.c_str());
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
    std::vector<double> sorted = r.secondsPerIteration;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t k = sorted.size();
    const double mean = k ? std::accumulate(sorted.begin(), sorted.end(), 0.0) / double(k) : 0.0;
    const double median = k == 0 ? 0.0 : (k % 2 ? sorted[k / 2] : 0.5 * (sorted[k / 2 - 1] + sorted[k / 2]));
    nlohmann::json j = {
        {"dofs", r.dofs},
        {"curves", o.curves},
        {"iterations", int(r.secondsPerIteration.size())},
        {"seconds_per_iteration", {{"mean", mean}, {"median", median}, {"max", k ? sorted.back() : 0.0}}},
        {"total_seconds", r.totalSeconds},
        {"energy", r.energy},
        {"min_curve_distance", r.minCurveDistance},
        {"d_min", r.dMin},
        {"intersection_cuts", r.intersectionCuts},
    };
    if (parser.isSet(stats)) core::writeFileAtomically(parser.value(stats).toStdString(), j.dump(1) + "\n");
    std::printf("pack-sphere: %d curves, %d DOFs, %d iterations, %.4f s per iteration (mean), min distance %.6g "
                "(d_min %.6g), %d cuts, %d rejected steps\n",
                o.curves, r.dofs, int(k), mean, r.minCurveDistance, r.dMin, r.intersectionCuts, r.rejectedSteps);
    return 0;
  } catch (const core::InputError& e) {
    return fail("pack-sphere", e.what());
  }
}

}  // namespace cw::app::cli
