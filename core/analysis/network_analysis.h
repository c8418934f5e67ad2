#pragma once
#include "core/analysis/network_to_rods.h"
#include "core/analysis/stability_analysis.h"
#include "core/project/project_settings.h"
#include "core/surface/heat_geodesics.h"

#include <future>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace cw::core {

class LimitSurfaceEmbedding;

/** How virtual edges measure their rest distance on the surface. */
enum class GeodesicMethod {
  Heat,        ///< the heat method, all sources in blocks (HeatGeodesics): the default
  CgalHeat,    ///< CGAL's heat method, one solve per source (GeodesicDistance): the reference
  Euclidean,   ///< straight lines
};
/** "heat", "heat-global", "euclidean"; std::nullopt for anything else. */
std::optional<GeodesicMethod> geodesicMethodNamed(std::string_view name);
std::string geodesicMethodName(GeodesicMethod method);

/** Fine enough for a search radius of a few mm on a model of about 100 mm. */
constexpr int kDefaultGeodesicLevel = 2;

/** Everything the structural analysis and load probing of a network are set up with, shared by
 *  the workstation and the CLI. */
struct NetworkAnalysisSetup {
  NetworkRodOptions rods;  ///< its millimetresPerUnit is the project's (see millimetresPerUnit)
  RodModelOptions model;
  double searchRadiusMm = 0;
  GeodesicMethod geodesics = GeodesicMethod::Heat;
  int geodesicLevel = kDefaultGeodesicLevel;
  int threads = 0;  ///< for the geodesics; 0: every hardware thread
};

/** Millimetres per model unit: the printed size over the surface's size. */
double millimetresPerUnit(double modelSizeMm, const LimitSurface& surface);

/** The set-up of an analysis with these parameters (the Analysis dock's fields, or the CLI's
 *  options over the project's remembered ones) of a print `modelSizeMm` across, on `surface`:
 *  scale, material, rod radius and search radius; the rest at its defaults. The workstation and
 *  the CLI both start from it. */
NetworkAnalysisSetup analysisSetup(const AnalysisParameters& parameters, double modelSizeMm, const LimitSurface& surface);

/** A network as rods on its surface, with the geodesics for its virtual edges: what analysis
 *  and probing both start from. Keeps a reference to `surface`. Throws InputError for a bad
 *  setup (see networkToRods) or an empty network. */
class PreparedNetwork {
public:
  PreparedNetwork(const Network& network, const LimitSurface& surface, const NetworkAnalysisSetup& setup);
  ~PreparedNetwork();
  PreparedNetwork(const PreparedNetwork&) = delete;
  PreparedNetwork& operator=(const PreparedNetwork&) = delete;

  const NetworkRods& rods() const { return rods_; }
  const NetworkAnalysisSetup& setup() const { return setup_; }
  /** Distances for findVirtualEdges, in mm, by the setup's method. */
  const GeodesicDistances& geodesics() const { return geodesics_; }
  VirtualEdgeOptions virtualEdgeOptions() const;

private:
  NetworkAnalysisSetup setup_;
  std::unique_ptr<LimitSurfaceEmbedding> embedding_;
  NetworkRods rods_;
  std::unique_ptr<GeodesicDistance> global_;
  std::shared_future<std::shared_ptr<const HeatGeodesics>> blocked_;  ///< being set up meanwhile
  GeodesicDistances geodesics_;
};

/** The structural analysis (analyzeStability) of a prepared network with the setup's model,
 *  search radius and geodesics. std::nullopt when `progress` asks to stop. */
std::optional<StabilityReport> analyzeNetwork(const PreparedNetwork& prepared, const ModalOptions& modal,
                                              int weakSpotCount, const AnalysisProgress& progress = {});

}  // namespace cw::core
