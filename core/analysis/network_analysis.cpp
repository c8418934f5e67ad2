#include "core/analysis/network_analysis.h"

#include "core/solver/embedding_surface.h"
#include "core/util/input_error.h"

namespace cw::core {

std::optional<GeodesicMethod> geodesicMethodNamed(std::string_view name) {
  if (name == "heat") return GeodesicMethod::Heat;
  if (name == "heat-global") return GeodesicMethod::CgalHeat;
  if (name == "euclidean") return GeodesicMethod::Euclidean;
  return std::nullopt;
}

std::string geodesicMethodName(GeodesicMethod method) {
  switch (method) {
    case GeodesicMethod::Heat: return "heat";
    case GeodesicMethod::CgalHeat: return "heat-global";
    case GeodesicMethod::Euclidean: return "euclidean";
  }
  return "heat";
}

double millimetresPerUnit(double modelSizeMm, const LimitSurface& surface) {
  if (!(modelSizeMm > 0) || !std::isfinite(modelSizeMm)) throw InputError("the model size must be positive");
  return modelSizeMm / surface.scale();
}

NetworkAnalysisSetup analysisSetup(const AnalysisParameters& parameters, double modelSizeMm, const LimitSurface& surface) {
  NetworkAnalysisSetup setup;
  setup.rods.millimetresPerUnit = millimetresPerUnit(modelSizeMm, surface);
  setup.rods.material.youngsModulus = parameters.youngsModulusMpa;
  setup.rods.material.poissonRatio = parameters.poissonRatio;
  setup.rods.material.density = parameters.densityGPerCm3 * kTonnesPerMm3PerGPerCm3;
  setup.rods.rodRadius = parameters.rodRadiusMm;
  setup.searchRadiusMm = parameters.searchRadiusMm;
  return setup;
}

PreparedNetwork::PreparedNetwork(const Network& network, const LimitSurface& surface, const NetworkAnalysisSetup& setup)
    : setup_(setup), embedding_(std::make_unique<LimitSurfaceEmbedding>(surface)) {
  if (network.curveCount() == 0) throw InputError("the network has no curves to analyse");
  if (!(setup.searchRadiusMm > 0) || !std::isfinite(setup.searchRadiusMm))
    throw InputError("the virtual-edge search radius must be positive");
  if (setup.geodesicLevel < 0 || setup.geodesicLevel > 5)
    throw InputError("the geodesic tessellation level must lie in [0, 5], not " + std::to_string(setup.geodesicLevel));
  rods_ = networkToRods(network, *embedding_, setup.rods);
  switch (setup.geodesics) {
    case GeodesicMethod::Heat: {
      // The heat method's set-up (tessellation, intrinsic Delaunay flips, two factorisations:
      // single-threaded) runs beside the rod model and its modes, which do not need it; the
      // first distance query waits for it. An error in it is thrown there.
      blocked_ = std::async(std::launch::async, [&surface, level = setup.geodesicLevel] {
                   return std::make_shared<const HeatGeodesics>(surface, level);
                 }).share();
      geodesics_ = [this](std::vector<GeodesicQuery>& queries, const AnalysisProgress& progress) {
        return surfaceGeodesics(rods_, *blocked_.get(), setup_.threads)(queries, progress);
      };
      break;
    }
    case GeodesicMethod::CgalHeat:
      global_ = std::make_unique<GeodesicDistance>(surface, setup.geodesicLevel);
      geodesics_ = surfaceGeodesics(rods_, *global_, setup.threads);
      break;
    case GeodesicMethod::Euclidean: geodesics_ = euclideanDistances(); break;
  }
}

PreparedNetwork::~PreparedNetwork() = default;

VirtualEdgeOptions PreparedNetwork::virtualEdgeOptions() const {
  VirtualEdgeOptions o;
  o.radius = setup_.searchRadiusMm;
  return o;
}

std::optional<StabilityReport> analyzeNetwork(const PreparedNetwork& prepared, const ModalOptions& modal,
                                              int weakSpotCount, const AnalysisProgress& progress) {
  StabilityOptions o;
  o.model = prepared.setup().model;
  o.modal = modal;
  o.virtualEdges = prepared.virtualEdgeOptions();
  o.weakSpotCount = weakSpotCount;
  return analyzeStability(prepared.rods().input, o, prepared.geodesics(), progress);
}

}  // namespace cw::core
