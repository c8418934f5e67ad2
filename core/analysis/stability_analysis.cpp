#include "core/analysis/stability_analysis.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>

namespace cw::core {

std::optional<StabilityReport> analyzeStability(const RodNetworkInput& input, const StabilityOptions& options,
                                                const GeodesicDistances& geodesics,
                                                const AnalysisProgress& progress) {
  if (!(options.virtualEdges.radius > 0)) throw InputError("the virtual-edge search radius must be positive");
  if (options.weakSpotCount < 0) throw InputError("the number of weak spots must not be negative");
  // Each stage reports into its own slice of [0, 1].
  const auto slice = [&](double from, double to) -> AnalysisProgress {
    if (!progress) return {};
    return [&progress, from, to](double f) { return progress(from + (to - from) * f); };
  };
  if (progress && !progress(0.0)) return std::nullopt;
  StabilityReport report;
  report.model = std::make_shared<const RodModel>(RodModel::build(input, options.model));
  auto modal = computeModes(*report.model, options.modal, slice(0.05, 0.75));
  if (!modal) return std::nullopt;
  report.modal = std::move(*modal);
  auto edges = findVirtualEdges(*report.model, options.virtualEdges, geodesics, slice(0.75, 0.97));
  if (!edges) return std::nullopt;
  report.virtualEdges = std::move(*edges);
  report.scores = scoreVirtualEdges(*report.model, report.virtualEdges, report.modal, options.scaling);
  const double separation = options.weakSpotSeparation > 0 ? options.weakSpotSeparation : options.virtualEdges.radius;
  report.weakSpots = rankWeakSpots(*report.model, report.virtualEdges, report.scores, options.weakSpotCount, separation);
  if (progress && !progress(1.0)) return std::nullopt;
  return report;
}

StabilitySummary summarize(const VirtualEdgeScores& scores, int bins, double upper) {
  if (bins < 1 || !(upper > 0)) throw InputError("a histogram needs at least one bin and a positive range");
  StabilitySummary s;
  s.peak = scores.peak;
  s.meanPeak = scores.mean;
  s.histogram.assign(bins, 0);
  for (double v : scores.edge)
    ++s.histogram[std::clamp(static_cast<int>(v / upper * bins), 0, bins - 1)];
  return s;
}

}  // namespace cw::core
