// curvework-cli pack: deformable packing (seed paper, section 4.3) on any mesh or project.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/cli/pack_support.h"
#include "core/library/presets.h"
#include "core/mesh/mesh_import.h"
#include "core/project/starting_project.h"
#include "core/solver/contact_connections.h"
#include "core/solver/pack_surface.h"
#include "core/surface/limit_surface.h"
#include "core/solver/sizing_field.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>

namespace cw::app::cli {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/** The packed curves' kinds go into the project's library (circles as the Circle preset sampled
 *  with the packing's vertex count, presets as they are), so the designer who opens the project
 *  can place more like them; not twice when a packed project is packed again. */
void addToLibrary(core::CurveLibrary& library, core::LibraryCurve curve) {
  for (const core::LibraryCurve& c : library.curves)
    if (c.closed == curve.closed && c.spline == curve.spline && c.controlPoints == curve.controlPoints &&
        c.sampleCount == curve.sampleCount)
      return;
  curve.name = library.uniqueName(curve.name);
  core::validateCurve(curve);  // a preset, with a vertex count the packing accepted: cannot throw
  library.curves.push_back(std::move(curve));
}

void addPackedCurvesToLibrary(core::CurveLibrary& library, const core::PackSurfaceOptions& o) {
  if (o.shapes.empty()) {
    core::LibraryCurve circle = core::makePreset("Circle");
    circle.sampleCount = o.vertices;
    addToLibrary(library, std::move(circle));
    return;
  }
  for (const core::PackShape& s : o.shapes) {
    bool inLibrary = false;
    for (const core::LibraryCurve& c : library.curves) inLibrary = inLibrary || c.name == s.name;
    for (const std::string& p : core::presetNames())
      if (!inLibrary && lower(p) == lower(s.name)) {
        core::LibraryCurve preset = core::makePreset(p);
        preset.sampleCount = int(s.polygon.size());
        addToLibrary(library, std::move(preset));
      }
  }
}

/** The options that are numbers, read into `o`; false and a message on a bad one. */
struct NumberOptions {
  QCommandLineOption curves{"curves", "Number of curves N (or --density with --sizing).", "N"};
  QCommandLineOption iterations{"iterations", "Largest number of Newton steps (default 500).", "K", "500"};
  QCommandLineOption coverage{"coverage",
                              "Without --sizing: the curves' flat area at their target size over the surface area "
                              "(default 1.5).",
                              "C", "1.5"};
  QCommandLineOption vertices{"vertices", "Vertices per circle and per preset curve (default 39: 79 DOFs).", "V", "39"};
  QCommandLineOption rod{"rod-radius",
                         QString("Printed rod radius over the bounding-box diagonal; d_min is half of it (default %1).")
                             .arg(core::PackSurfaceOptions{}.rodRadius, 0, 'g', 4),
                         "F"};
  QCommandLineOption dmax{"d-max",
                          QString("Barrier range over the bounding-box diagonal (default %1).")
                              .arg(core::PackSurfaceOptions{}.dMax, 0, 'g', 4),
                          "F"};
  QCommandLineOption density{"density",
                             "With --sizing, instead of --curves: this fraction in (0, 1] of as many curves as fit "
                             "at the painted sizes.",
                             "D"};
  QCommandLineOption seed{"seed", "Seed of the dart throwing, the mix and random orientations (default 1).", "S", "1"};
  QCommandLineOption until{"until",
                           "Stop once the energy falls by less than this fraction of itself over 10 iterations.",
                           "REL"};
  QCommandLineOption threads{"threads", "Solver threads (default: all; the result does not depend on it).", "T"};

  QList<QCommandLineOption> all() const {
    return {curves, iterations, coverage, vertices, rod, dmax, density, seed, until, threads};
  }

  bool read(const QCommandLineParser& p, core::PackSurfaceOptions& o, std::string& error) const {
    double n = o.curves, it = o.iterations, v = o.vertices, s = 1, t = o.threads;
    if (!readNumber(p, curves, n, true, error) || !readNumber(p, iterations, it, true, error) ||
        !readNumber(p, coverage, o.coverage, false, error) || !readNumber(p, vertices, v, true, error) ||
        !readNumber(p, rod, o.rodRadius, false, error) || !readNumber(p, dmax, o.dMax, false, error) ||
        !readNumber(p, density, o.density, false, error) || !readNumber(p, seed, s, false, error) ||
        !readNumber(p, until, o.untilRelativeChange, false, error) || !readNumber(p, threads, t, true, error))
      return false;
    if (!(s >= 0 && s < 1.8e19 && s == std::floor(s))) {
      error = "--seed must be a whole number of 0 or more";
      return false;
    }
    if (p.isSet(density) && !(o.density > 0 && o.density <= 1)) {
      error = "--density must be a number in (0, 1]";
      return false;
    }
    o.curves = int(n);
    o.iterations = int(it);
    o.vertices = int(v);
    o.seed = std::uint64_t(s);
    o.threads = int(t);
    return true;
  }
};

/** The input as a project: a mesh starts a new one, with the presets in its library. */
core::Project readInput(const std::string& input, bool repair) {
  if (std::filesystem::path(input).extension() == ".cwk") return core::loadProject(input);
  core::Project project = core::startingProject();
  core::MeshImportOptions options;
  options.repair = repair;
  project.mesh = core::importMesh(input, options).mesh;
  project.meshSource = std::filesystem::path(input).filename().string();
  project.network = core::Network(project.mesh.faceCount());
  return project;
}

/** The project's curves that stay: all, the locked ones, or none. */
core::Network keptCurves(const core::Network& net, const std::string& keep) {
  core::Network kept = net;
  for (int i = kept.curveCount() - 1; i >= 0; --i)
    if (keep == "none" || (keep == "locked" && !kept.isLocked(i))) kept.removeCurve(i);
  kept.setPulls({});
  return kept;
}

nlohmann::json statistics(const core::PackSurfaceResult& r, const core::PackSurfaceOptions& o) {
  const int packed = r.network.curveCount() - r.keptCurves;
  nlohmann::json j = packStatistics(r, packed);
  j["rejected_steps"] = r.rejectedSteps;
  j["converged"] = r.converged;
  j["settled"] = r.settled;
  j["kept_curves"] = r.keptCurves;
  j["target_scale"] = r.targetScale;
  j["surface_area"] = r.surfaceArea;
  j["rod_radius"] = r.network.parameters().rodRadius;
  j["d_max"] = r.network.parameters().dMax;
  j["seed"] = o.seed;
  j["orientation"] = core::packOrientationName(o.orientation);
  j["coverage"] = r.coverage;
  std::map<std::string, int> counts;
  const std::vector<core::PackShape> shapes = o.shapes.empty() ? std::vector{core::circleShape(o.vertices)} : o.shapes;
  for (int k : r.shapeOf) ++counts[shapes[k].name];
  j["curve_counts"] = counts;
  return j;
}

/** The options that are words and files. */
struct WordOptions {
  QCommandLineOption curve{"curve",
                           "A kind of curve NAME[:WEIGHT] from the project's library, else the presets (any case); "
                           "repeat for a mix in proportion to the weights (default: circles).",
                           "NAME[:W]"};
  QCommandLineOption sizing{"sizing",
                            "Sizing field: a target size (model units) per control vertex, as text or JSON (default: "
                            "the project's painted field, if any).",
                            "FILE"};
  QCommandLineOption orientation{"orientation", "random, fixed (along world z) or curvature (default fixed).", "O",
                                 "fixed"};
  QCommandLineOption seeding{"seeding", "darts (Poisson disk) or farthest (farthest-point; default darts).", "S",
                             "darts"};
  QCommandLineOption keep{"keep", "A project's curves that stay: locked, all or none (default locked).", "K", "locked"};
  QCommandLineOption connect{"connect",
                             "After growing, connect every pair of curves that touch (within d_max) at their closest "
                             "points, so the packing prints as one piece."};
  QCommandLineOption out{"out", "Project file to write (.cwk).", "result.cwk"};
  QCommandLineOption stats{"stats", "Statistics file to write (JSON).", "stats.json"};
  QCommandLineOption repair = repairOption();

  QList<QCommandLineOption> all() const { return {curve, sizing, orientation, seeding, keep, connect, out, stats, repair}; }

  /** The choices among words; false and a message on a bad one. */
  bool read(const QCommandLineParser& p, core::PackSurfaceOptions& o, std::string& keepWhat, std::string& error) const {
    keepWhat = lower(p.value(keep).toStdString());
    if (keepWhat != "locked" && keepWhat != "all" && keepWhat != "none") {
      error = "--keep must be locked, all or none";
      return false;
    }
    const std::string seedWith = lower(p.value(seeding).toStdString());
    if (seedWith != "darts" && seedWith != "farthest") {
      error = "--seeding must be darts or farthest";
      return false;
    }
    o.seeding = seedWith == "darts" ? core::PackSeeding::DartThrowing : core::PackSeeding::FarthestPoint;
    return true;
  }
};

/** What the packing takes from the project: the mix named, the sizing field, the kept curves.
 *  Throws InputError for a bad name, weight or sizing file. */
void fromProject(const QCommandLineParser& p, const WordOptions& w, const core::Project& project,
                 const std::string& keepWhat, core::PackSurfaceOptions& o) {
  o.orientation = core::packOrientationFromName(p.value(w.orientation).toStdString());
  std::vector<std::pair<std::string, double>> mix;
  for (const QString& m : p.values(w.curve)) mix.push_back(core::parseMixEntry(m.toStdString()));
  if (!mix.empty()) o.shapes = core::packShapesByName(project.library, mix, o.vertices);
  o.sizing = p.isSet(w.sizing) ? core::loadSizingFile(p.value(w.sizing).toStdString(), project.mesh.vertexCount())
                               : project.sizing;
  if (o.density > 0 && o.sizing.empty())
    throw core::InputError("--density needs a sizing field (--sizing FILE, or one painted in the project)");
  const core::Network kept = keptCurves(project.network, keepWhat);
  if (kept.curveCount() > 0) o.keepOuts = kept;
}

/** Connects the touching curves of the result; how many pairs. */
int connectTouching(const core::ControlMesh& mesh, core::Network& network) {
  const core::LimitSurface surface(mesh);
  const auto found = core::contactConnections(core::LimitSurfaceEmbedding(surface), network, network.parameters().dMax);
  for (const core::Connection& c : found) network.addConnection(c);
  return int(found.size());
}

}  // namespace

int runPack(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Deformable packing (seed paper, section 4.3) on the Loop limit surface of a mesh or a project's mesh: "
      "curves from the library (circles unless --curve names others), centred at Poisson-disk samples thrown as "
      "darts with geodesic distances and spaced by their sizes, started small and grown by the scale energy toward "
      "their target sizes: one size at which their flat areas sum to COVERAGE times the surface area, or the sizing "
      "field's average over each curve as it moves. A project's locked curves stay where they are and are packed "
      "around (see --keep). Lengths are fractions of the mesh's bounding-box diagonal unless named. Writes a "
      "project with the mesh embedded and the packed network, and the run's statistics as JSON.");
  parser.addPositionalArgument("input", "Mesh (.obj .off .ply .stl) or project (.cwk).");
  const NumberOptions numbers;
  const WordOptions words;
  parser.addOptions(numbers.all());
  parser.addOptions(words.all());
  if (int rc = parseOrExit(parser, "pack", args, 1, 1); rc >= 0) return rc;
  if (parser.isSet(numbers.curves) == parser.isSet(numbers.density))
    return usageError("pack", "give either --curves N or --density D (see --help)");
  core::PackSurfaceOptions o;
  std::string error, keepWhat;
  if (!numbers.read(parser, o, error) || !words.read(parser, o, keepWhat, error)) return usageError("pack", error);
  try {
    core::Project project = readInput(parser.positionalArguments().first().toStdString(), parser.isSet(words.repair));
    fromProject(parser, words, project, keepWhat, o);
    core::PackSurfaceResult r = core::packSurface(project.mesh, o);
    const int connected = parser.isSet(words.connect) ? connectTouching(project.mesh, r.network) : 0;
    project.network = r.network;
    project.parameters.rodRadius = r.network.parameters().rodRadius;
    project.sizing = o.sizing;
    addPackedCurvesToLibrary(project.library, o);
    if (parser.isSet(words.out)) core::saveProject(project, parser.value(words.out).toStdString());
    if (parser.isSet(words.stats)) {
      nlohmann::json j = statistics(r, o);
      j["connections_added"] = connected;
      core::writeFileAtomically(parser.value(words.stats).toStdString(), j.dump(1) + "\n");
    }
    printPackSummary("pack", r, r.network.curveCount() - r.keptCurves);
    return 0;
  } catch (const core::InputError& e) {
    return fail("pack", e.what());
  } catch (const std::exception& e) {
    return fail("pack", std::string("unexpected error: ") + e.what());
  }
}

}  // namespace cw::app::cli
