#include "views/virtual_edge_paths.h"

#include "core/analysis/stability_analysis.h"

#include <algorithm>
#include <cmath>

namespace cw::views {
namespace {

constexpr int kPathPieces = 6;

std::vector<Eigen::Vector3d> overSurface(const core::RodNode& a, const core::RodNode& b, double rodRadiusMm,
                                         double mmPerUnit) {
  const double length = (b.rest - a.rest).norm();
  const bool haveNormals = a.normal.norm() > 0.5 && b.normal.norm() > 0.5;
  const double turn = haveNormals ? std::acos(std::clamp(a.normal.dot(b.normal), -1.0, 1.0)) : 0.0;
  const double sag = 0.125 * length * turn;  // L^2 / 8R with R = L / turn
  std::vector<Eigen::Vector3d> path;
  for (int i = 0; i <= kPathPieces; ++i) {
    const double t = static_cast<double>(i) / kPathPieces;
    Eigen::Vector3d p = (1 - t) * a.rest + t * b.rest;
    if (haveNormals) p += ((1 - t) * a.normal + t * b.normal).normalized() * (rodRadiusMm + 4 * t * (1 - t) * sag);
    path.push_back(p / mmPerUnit);
  }
  return path;
}

}  // namespace

std::vector<ScoredSegment> virtualEdgePaths(const core::StabilityReport& report, double rodRadiusMm,
                                            double millimetresPerUnit) {
  std::vector<ScoredSegment> out;
  const auto& nodes = report.model->nodes();
  for (std::size_t e = 0; e < report.virtualEdges.size(); ++e)
    out.push_back({overSurface(nodes[report.virtualEdges[e].a], nodes[report.virtualEdges[e].b], rodRadiusMm,
                               millimetresPerUnit),
                   report.scores.edge[e]});
  return out;
}

double robustUpperScore(const std::vector<ScoredSegment>& segments, double quantile) {
  if (segments.empty()) return 1.0;
  std::vector<double> s;
  for (const ScoredSegment& g : segments) s.push_back(g.score);
  const std::size_t k = std::min(s.size() - 1, static_cast<std::size_t>(quantile * static_cast<double>(s.size() - 1)));
  std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k), s.end());
  return s[k] > 0 ? s[k] : 1.0;
}

}  // namespace cw::views
