// curvework-cli analyze / probe: the structural analysis of a project's curve network (seed
// paper, section 5) and load probing (section 6.3), as JSON.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/cli/load_surface.h"
#include "core/analysis/network_analysis.h"
#include "core/analysis/probe.h"
#include "core/analysis/stability_analysis.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"
#include "views/offscreen_render.h"
#include "views/virtual_edge_paths.h"

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

namespace cw::app::cli {
namespace {

bool number(const QCommandLineParser& p, const QCommandLineOption& o, double& out, std::string& error) {
  if (!p.isSet(o)) return true;
  bool ok = false;
  out = p.value(o).toDouble(&ok);
  if (!ok) error = "--" + o.names().first().toStdString() + " must be a number";
  return ok;
}

bool integer(const QCommandLineParser& p, const QCommandLineOption& o, int& out, std::string& error) {
  if (!p.isSet(o)) return true;
  bool ok = false;
  out = p.value(o).toInt(&ok);
  if (!ok) error = "--" + o.names().first().toStdString() + " must be an integer";
  return ok;
}

/** Options both commands share: material, rod radius, discretisation, search radius, geodesics. */
struct Common {
  // Unset options take what the project remembers of its last analysis in the workstation.
  QCommandLineOption radius{"radius", "Virtual-edge search radius in mm (default: the project's last, else 5% of the "
                                      "model size).", "MM"};
  QCommandLineOption youngs{"youngs-modulus", "Young's modulus in MPa (default: the project's last, else 1700, PA12).",
                            "MPA"};
  QCommandLineOption poisson{"poisson-ratio", "Poisson ratio (default: the project's last, else 0.4).", "NU"};
  QCommandLineOption density{"density", "Density in g/cm^3 (default: the project's last, else 1.01).", "G_CM3"};
  QCommandLineOption rod{"rod-radius", "Printed rod radius in mm (default: the project's last, else its rod radius "
                                       "scaled).", "MM"};
  QCommandLineOption segment{"segment", "Rod edge length in mm after down-sampling (default 4 rod radii).", "MM"};
  QCommandLineOption noFuse{"no-fuse", "Do not join curves where they touch."};
  QCommandLineOption geodesics{"geodesics", "'heat' (heat method on the whole limit surface, the sources "
                               "solved 32 at a time, default), 'heat-global' (CGAL's, one solve per source: the "
                               "reference, slower) or 'euclidean'.",
                               "KIND", "heat"};
  QCommandLineOption level{"geodesic-level", "Tessellation level of the heat method (default 2).", "L", "2"};
  QCommandLineOption out{"out", "Write the JSON report here instead of printing it.", "FILE"};
  QCommandLineOption repair = repairOption();

  void add(QCommandLineParser& p) { p.addOptions({radius, youngs, poisson, density, rod, segment, noFuse, geodesics, level, out, repair}); }
};

/** The project's network as rods with the geodesics for its virtual edges. */
struct Prepared {
  LoadedSurface loaded;
  std::unique_ptr<core::LimitSurface> surface;
  std::unique_ptr<core::PreparedNetwork> network;
  const core::NetworkRods& rods() const { return network->rods(); }
  double searchRadius() const { return network->setup().searchRadiusMm; }
};

/** Reads the shared options and the project; "" on success, else the reason (usage errors start
 *  with "usage: "). `threads` for the geodesics. */
std::string prepare(const QCommandLineParser& p, const Common& c, Prepared& out, int threads) {
  std::string error;
  core::AnalysisParameters given;  // the options' values, where set
  core::RodModelOptions model;     // discretisation and geodesics: options only
  int geodesicLevel = core::kDefaultGeodesicLevel;
  if (!number(p, c.youngs, given.youngsModulusMpa, error) || !number(p, c.poisson, given.poissonRatio, error) ||
      !number(p, c.density, given.densityGPerCm3, error) || !number(p, c.rod, given.rodRadiusMm, error) ||
      !number(p, c.radius, given.searchRadiusMm, error) || !number(p, c.segment, model.segmentLength, error) ||
      !integer(p, c.level, geodesicLevel, error))
    return "usage: " + error;
  const auto method = core::geodesicMethodNamed(p.value(c.geodesics).toStdString());
  if (!method) return "usage: --geodesics must be 'heat', 'heat-global' or 'euclidean'";

  out.loaded = loadSurface(p.positionalArguments().first().toStdString(), p.isSet(c.repair));
  if (out.loaded.network.curveCount() == 0) throw core::InputError("the project has no curves to analyse");
  out.surface = std::make_unique<core::LimitSurface>(out.loaded.mesh);
  core::validateParameters(out.loaded.parameters);
  const double modelSize = out.loaded.parameters.modelSizeMm;
  // What no option says: the project's last analysis, else what the workstation starts from.
  core::AnalysisParameters a =
      out.loaded.settings.analysis
          ? *out.loaded.settings.analysis
          : core::defaultAnalysisParameters(
                modelSize, out.loaded.parameters.rodRadius * core::millimetresPerUnit(modelSize, *out.surface));
  if (p.isSet(c.youngs)) a.youngsModulusMpa = given.youngsModulusMpa;
  if (p.isSet(c.poisson)) a.poissonRatio = given.poissonRatio;
  if (p.isSet(c.density)) a.densityGPerCm3 = given.densityGPerCm3;
  if (p.isSet(c.rod)) a.rodRadiusMm = given.rodRadiusMm;
  if (p.isSet(c.radius)) a.searchRadiusMm = given.searchRadiusMm;
  core::NetworkAnalysisSetup setup = core::analysisSetup(a, modelSize, *out.surface);
  setup.threads = threads;
  setup.model = model;
  setup.model.fuseContacts = !p.isSet(c.noFuse);
  setup.geodesicLevel = geodesicLevel;
  setup.geodesics = *method;
  out.network = std::make_unique<core::PreparedNetwork>(out.loaded.network, *out.surface, setup);
  return "";
}

nlohmann::json site(const core::RodSite& s) { return {{"curve", s.curve}, {"t_mm", s.t}}; }
nlohmann::json point(const Eigen::Vector3d& x) { return {x.x(), x.y(), x.z()}; }

void writeReport(const QCommandLineParser& p, const Common& c, const nlohmann::json& j) {
  const std::string text = j.dump(1) + "\n";
  if (p.isSet(c.out)) core::writeFileAtomically(p.value(c.out).toStdString(), text);
  else std::fputs(text.c_str(), stdout);
}

nlohmann::json modelJson(const core::RodModel& m, const Prepared& prep) {
  nlohmann::json comps = nlohmann::json::array();
  for (const core::RodComponent& comp : m.components())
    comps.push_back({{"curves", comp.curves}, {"length_mm", comp.length}, {"analysed", comp.modelled}});
  return {{"millimetres_per_unit", prep.rods().millimetresPerUnit},
          {"rod_radius_mm", m.rodRadius()},
          {"segment_length_mm", m.segmentLength()},
          {"youngs_modulus_mpa", m.material().youngsModulus},
          {"poisson_ratio", m.material().poissonRatio},
          {"density_g_per_cm3", m.material().density / core::kTonnesPerMm3PerGPerCm3},
          {"curves", m.curves().size()},
          {"nodes", m.nodes().size()},
          {"dofs", m.dofCount()},
          {"bodies", m.bodies().size()},
          {"connections", m.explicitJunctionCount()},
          {"fused_contacts", static_cast<int>(m.junctions().size()) - m.explicitJunctionCount()},
          {"components", comps}};
}

/** The analysis report (the keys are listed in the README). */
nlohmann::json analysisJson(const Prepared& prep, const core::StabilityReport& r) {
  const core::RodModel& m = *r.model;
  nlohmann::json edges = nlohmann::json::array();
  for (std::size_t e = 0; e < r.virtualEdges.size(); ++e) {
    const core::VirtualEdge& v = r.virtualEdges[e];
    edges.push_back({{"a", site(m.nodes()[v.a].site)},
                     {"b", site(m.nodes()[v.b].site)},
                     {"length_mm", v.length},
                     {"geodesic_mm", v.geodesic},
                     {"score", r.scores.edge[e]},
                     {"mode", r.scores.mode[e]}});
  }
  nlohmann::json weak = nlohmann::json::array();
  for (std::size_t k = 0; k < r.weakSpots.size(); ++k) {
    const core::WeakSpot& w = r.weakSpots[k];
    weak.push_back({{"rank", k + 1},
                    {"score", w.score},
                    {"mode", w.mode},
                    {"location_mm", point(w.location)},
                    {"a", site(w.a)},
                    {"b", site(w.b)},
                    {"connection", {{"curve_a", w.a.curve},
                                    {"t_a", prep.rods().restArcLength(w.a)},
                                    {"curve_b", w.b.curve},
                                    {"t_b", prep.rods().restArcLength(w.b)}}}});
  }
  return {
      {"model", modelJson(m, prep)},
      {"eigenvalues", std::vector<double>(r.modal.eigenvalues.data(), r.modal.eigenvalues.data() + r.modal.eigenvalues.size())},
      {"frequencies_hz", [&] {
         const Eigen::VectorXd f = r.modal.frequencies();
         return std::vector<double>(f.data(), f.data() + f.size());
       }()},
      {"rigid_modes_excluded", r.modal.rigidModesExcluded},
      {"mechanisms", r.modal.mechanismCount},
      {"components", modelJson(m, prep)["components"]},
      {"search_radius_mm", prep.searchRadius()},
      {"score_scaling", "unit_energy"},
      {"peak_score", r.scores.peak},
      {"mean_score", r.scores.mean},
      {"virtual_edges", edges},
      {"weak_spots", weak},
  };
}

/** The network with its virtual edges coloured by score, as the GUI's heatmap shows it. */
void renderHeatmap(const Prepared& prep, const core::StabilityReport& r, const std::string& path) {
  views::RenderContent c;
  const core::Network& net = prep.loaded.network;
  c.network = views::makeNetworkDisplay(net, *prep.surface, {}, net.parameters().rodRadius);
  c.heatmap = views::virtualEdgePaths(r, prep.rods().input.rodRadius, prep.rods().millimetresPerUnit);
  c.heatHi = views::robustUpperScore(c.heatmap);
  views::RenderOptions o;
  o.subdivisionLevel = prep.loaded.parameters.displaySubdivisionLevel;
  views::renderToPng(*prep.surface, o, path, c);
}

}  // namespace

int runAnalyze(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Structural analysis of a project's curve network (seed paper, section 5): discrete elastic rods with rigid "
      "junctions, the lowest deformation modes (K u = lambda M u, lumped mass; eigenvalues in 1/s^2, rigid-body "
      "modes excluded), virtual edges between nearby curves scored by their strain rate (eq. 14, each mode scaled "
      "to 1 N mm of elastic energy), and the weak spots, best first. Units: mm, N, MPa.");
  parser.addPositionalArgument("project", "A .cwk project with curves.");
  Common common;
  common.add(parser);
  const QCommandLineOption modes("modes", "Number of deformation modes (default 20).", "N", "20");
  const QCommandLineOption spots("weak-spots", "Number of weak spots to list (default 10).", "N", "10");
  const QCommandLineOption heatmap("heatmap", "Also render the network with its virtual edges coloured by score (blue 0 "
                                              "to red at the 99th percentile) to this PNG; needs an X display.", "FILE");
  const QCommandLineOption threads(
      "threads",
      QString("Threads for the geodesics (default: the hardware threads, here %1). The report does not depend on it.")
          .arg(core::hardwareThreadCount()),
      "N");
  parser.addOptions({modes, spots, heatmap, threads});
  if (int rc = parseOrExit(parser, "analyze", args, 1, 1); rc >= 0) return rc;
  try {
    Prepared prep;
    core::StabilityOptions o;
    std::string error;
    int geodesicThreads = core::hardwareThreadCount();
    if (!integer(parser, modes, o.modal.modeCount, error) || !integer(parser, spots, o.weakSpotCount, error) ||
        !integer(parser, threads, geodesicThreads, error)) {
      std::fprintf(stderr, "curvework-cli analyze: %s\n", error.c_str());
      return 2;
    }
    if (geodesicThreads < 1) {
      std::fprintf(stderr, "curvework-cli analyze: --threads must be at least 1, not %d\n", geodesicThreads);
      return 2;
    }
    if (parser.isSet(heatmap) && !views::displayAvailable())
      throw core::InputError("--heatmap needs an X display; run under 'xvfb-run -a curvework-cli analyze ...'");
    if (const std::string e = prepare(parser, common, prep, geodesicThreads); !e.empty()) {
      std::fprintf(stderr, "curvework-cli analyze: %s\n", e.substr(7).c_str());
      return 2;
    }
    if (const auto& last = prep.loaded.settings.analysis; last && !parser.isSet(modes)) o.modal.modeCount = last->modeCount;
    const auto r = core::analyzeNetwork(*prep.network, o.modal, o.weakSpotCount);
    const nlohmann::json j = analysisJson(prep, *r);
    writeReport(parser, common, j);
    if (parser.isSet(heatmap)) renderHeatmap(prep, *r, parser.value(heatmap).toStdString());
    return 0;
  } catch (const core::InputError& e) {
    return fail("analyze", e.what());
  }
}

int runProbe(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Load probing (seed paper, section 6.3): concentrated forces along the inward surface normal at LOADS "
      "places spread over the network, each solved to its nonlinear static equilibrium with the lowest 5% (or "
      "--support-fraction) of the model along UP held as if it stood on a table; reports the peak relative displacement between nearby "
      "curves (eq. 13) per load, their mean (average_peak) and maximum (peak).");
  parser.addPositionalArgument("project", "A .cwk project with curves.");
  Common common;
  common.add(parser);
  const QCommandLineOption loads("loads", "Number of load cases (default 1000).", "N", "1000");
  const QCommandLineOption force("force", "Force per load in N (default 0.1).", "N", "0.1");
  const QCommandLineOption up("up", "Up axis for the supports: x, y or z (default z).", "AXIS", "z");
  const QCommandLineOption threads(
      "threads",
      QString("Load cases solved at once, one per thread (default: the hardware threads, here %1). The "
              "report does not depend on it.")
          .arg(core::hardwareThreadCount()),
      "N");
  const QCommandLineOption supportFraction(
      "support-fraction", "Held nodes: those in this lowest fraction of the model's height along UP (default 0.05).",
      "F", "0.05");
  parser.addOptions({loads, force, up, threads, supportFraction});
  if (int rc = parseOrExit(parser, "probe", args, 1, 1); rc >= 0) return rc;
  try {
    Prepared prep;
    core::ProbeOptions o;
    std::string error;
    if (!integer(parser, loads, o.loadCount, error) || !number(parser, force, o.force, error) ||
        !integer(parser, threads, o.threads, error) || !number(parser, supportFraction, o.supportFraction, error)) {
      std::fprintf(stderr, "curvework-cli probe: %s\n", error.c_str());
      return 2;
    }
    if (o.threads < 1) {  // before the model is built: a typo should not cost the set-up
      std::fprintf(stderr, "curvework-cli probe: --threads must be at least 1, not %d\n", o.threads);
      return 2;
    }
    if (!(o.supportFraction > 0.0 && o.supportFraction <= 1.0)) {
      std::fprintf(stderr, "curvework-cli probe: --support-fraction must lie in (0, 1], not %g\n", o.supportFraction);
      return 2;
    }
    const QString axis = parser.value(up);
    if (axis != "x" && axis != "y" && axis != "z") {
      std::fprintf(stderr, "curvework-cli probe: --up must be x, y or z\n");
      return 2;
    }
    o.up = Eigen::Vector3d::Unit(axis == "x" ? 0 : axis == "y" ? 1 : 2);
    if (const std::string e = prepare(parser, common, prep, o.threads); !e.empty()) {
      std::fprintf(stderr, "curvework-cli probe: %s\n", e.substr(7).c_str());
      return 2;
    }
    const core::RodModel m = core::RodModel::build(prep.rods().input, prep.network->setup().model);
    const std::vector<core::VirtualEdge> edges =
        *core::findVirtualEdges(m, prep.network->virtualEdgeOptions(), prep.network->geodesics());
    const auto r = core::probeNetwork(m, edges, o);
    nlohmann::json samples = nlohmann::json::array();
    for (const core::ProbeSample& s : r->samples)
      samples.push_back({{"site", site(m.nodes()[s.node].site)},
                         {"position_mm", point(m.nodes()[s.node].rest)},
                         {"force_n", point(s.force)},
                         {"peak", s.peak},
                         {"converged", s.converged}});
    const nlohmann::json j = {
        {"model", modelJson(m, prep)},
        {"loads", r->samples.size()},
        {"force_n", o.force},
        {"supports", r->supports.size()},
        {"virtual_edges", edges.size()},
        {"search_radius_mm", prep.searchRadius()},
        {"average_peak", r->averagePeak},
        {"peak", r->peak},
        {"unconverged", r->unconverged},
        {"samples", samples},
    };
    writeReport(parser, common, j);
    return 0;
  } catch (const core::InputError& e) {
    return fail("probe", e.what());
  }
}

}  // namespace cw::app::cli
