#include "core/analysis/probe.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace cw::core {

std::vector<int> probeLocations(const RodModel& model, const std::vector<int>& supports, int count,
                                const Eigen::Vector3d& up) {
  const std::unordered_set<int> held(supports.begin(), supports.end());
  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(model.nodes().size()); ++i)
    if (model.nodes()[i].body < 0 && !held.count(i)) candidates.push_back(i);
  std::vector<int> chosen;
  if (candidates.empty() || count <= 0) return chosen;
  std::vector<double> dist(candidates.size(), std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  for (std::size_t k = 1; k < candidates.size(); ++k)
    if (up.dot(model.nodes()[candidates[k]].rest) > up.dot(model.nodes()[candidates[next]].rest)) next = k;
  while (static_cast<int>(chosen.size()) < std::min<int>(count, static_cast<int>(candidates.size()))) {
    chosen.push_back(candidates[next]);
    const Eigen::Vector3d& x = model.nodes()[candidates[next]].rest;
    std::size_t far = 0;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      dist[k] = std::min(dist[k], (model.nodes()[candidates[k]].rest - x).norm());
      if (dist[k] > dist[far]) far = k;
    }
    next = far;
  }
  return chosen;
}

std::optional<ProbeResult> probeNetwork(const RodModel& model, const std::vector<VirtualEdge>& edges,
                                        const ProbeOptions& options, const AnalysisProgress& progress) {
  if (options.loadCount < 1) throw InputError("probing needs at least one load");
  if (!(std::isfinite(options.force) && options.force > 0)) throw InputError("the probing force must be positive");
  ProbeResult result;
  result.supports = options.supports.empty() ? defaultSupports(model, options.up, options.supportFraction)
                                             : options.supports;
  const StaticSolver solver(model, result.supports);
  const std::vector<int> nodes = probeLocations(model, result.supports, options.loadCount, options.up);

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const RodNode& n : model.nodes()) centroid += n.rest;
  centroid /= static_cast<double>(model.nodes().size());

  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const double done = static_cast<double>(k) / nodes.size();
    if (progress && !progress(done)) return std::nullopt;
    const RodNode& node = model.nodes()[nodes[k]];
    const Eigen::Vector3d outward =
        node.normal.squaredNorm() > 0 ? node.normal : Eigen::Vector3d((node.rest - centroid).normalized());
    ProbeSample sample;
    sample.node = nodes[k];
    sample.force = -options.force * outward;
    const std::vector<NodalLoad> loads{{sample.node, sample.force, Eigen::Vector3d::Zero()}};
    const AnalysisProgress inner = progress ? AnalysisProgress([&](double f) {
      return progress(done + f / static_cast<double>(nodes.size()));
    })
                                            : AnalysisProgress();
    const auto sol = solver.solve(loads, options.statics, inner);
    if (!sol) return std::nullopt;
    sample.converged = sol->converged;
    sample.iterations = sol->iterations;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const double strain = std::abs(edgeStrain(edges[e], sol->state));
      if (strain > sample.peak) {
        sample.peak = strain;
        sample.peakEdge = static_cast<int>(e);
      }
    }
    result.unconverged += !sample.converged;
    result.averagePeak += sample.peak;
    if (sample.peak > result.peak) {
      result.peak = sample.peak;
      result.peakSample = static_cast<int>(result.samples.size());
    }
    result.samples.push_back(sample);
  }
  if (!result.samples.empty()) result.averagePeak /= static_cast<double>(result.samples.size());
  if (progress && !progress(1.0)) return std::nullopt;
  return result;
}

}  // namespace cw::core
