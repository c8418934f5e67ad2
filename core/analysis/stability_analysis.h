#pragma once
#include "core/analysis/modal_analysis.h"
#include "core/analysis/rod_model.h"
#include "core/analysis/virtual_edges.h"

#include <memory>
#include <optional>
#include <vector>

namespace cw::core {

struct StabilityOptions {
  RodModelOptions model;
  ModalOptions modal;
  VirtualEdgeOptions virtualEdges;  ///< its radius must be set
  ModeScaling scaling = ModeScaling::UnitEnergy;
  int weakSpotCount = 10;
  double weakSpotSeparation = 0.0;  ///< 0 picks the search radius
};

/** The structural analysis of section 5: the rod model, its lowest deformation modes, the
 *  virtual edges with their scores, and the weak spots, best first. */
struct StabilityReport {
  std::shared_ptr<const RodModel> model;
  ModalAnalysis modal;
  std::vector<VirtualEdge> virtualEdges;
  VirtualEdgeScores scores;
  std::vector<WeakSpot> weakSpots;
};

/** Builds the model, runs the eigenanalysis, sets up and scores the virtual edges and ranks the
 *  weak spots. std::nullopt when `progress` asks to stop. Throws InputError for bad input. */
std::optional<StabilityReport> analyzeStability(const RodNetworkInput& input, const StabilityOptions& options,
                                                const GeodesicDistances& geodesics = {},
                                                const AnalysisProgress& progress = {});

/** Before/after figures of a report: the peak score, the mean of the per-edge peaks and a
 *  histogram of the edge scores over [0, upper] (the last bin also counts scores above). */
struct StabilitySummary {
  double peak = 0.0;
  double meanPeak = 0.0;
  std::vector<int> histogram;
};
StabilitySummary summarize(const VirtualEdgeScores& scores, int bins, double upper);

}  // namespace cw::core
