#include "core/analysis/virtual_edges.h"

#include "core/util/input_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace cw::core {
namespace {

std::uint64_t cellKey(long x, long y, long z) {
  return (std::uint64_t(x & 0x1fffff) << 42) | (std::uint64_t(y & 0x1fffff) << 21) | std::uint64_t(z & 0x1fffff);
}

}  // namespace

GeodesicDistances perSource(PerSourceDistances distances) {
  return [distances = std::move(distances)](std::vector<GeodesicQuery>& queries, const AnalysisProgress& progress) {
    for (std::size_t q = 0; q < queries.size(); ++q) {
      if (progress && q % 64 == 0 && !progress(static_cast<double>(q) / static_cast<double>(queries.size())))
        return false;
      GeodesicQuery& query = queries[q];
      query.distances.assign(query.targets.size(), 0.0);
      distances(query.source, query.targets, query.distances);
    }
    return true;
  };
}

GeodesicDistances euclideanDistances() {
  return perSource([](const GeodesicEnd& s, std::span<const GeodesicEnd> t, std::span<double> out) {
    for (std::size_t i = 0; i < t.size(); ++i) out[i] = (t[i].position - s.position).norm();
  });
}

GeodesicDistances sphereDistances(const Eigen::Vector3d& center, double radius) {
  if (!(radius > 0)) throw InputError("sphere radius must be positive");
  return perSource([center, radius](const GeodesicEnd& s, std::span<const GeodesicEnd> t, std::span<double> out) {
    const Eigen::Vector3d a = (s.position - center).normalized();
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Eigen::Vector3d b = (t[i].position - center).normalized();
      out[i] = radius * std::atan2(a.cross(b).norm(), a.dot(b));
    }
  });
}

std::optional<std::vector<VirtualEdge>> findVirtualEdges(const RodModel& model, const VirtualEdgeOptions& options,
                                                         const GeodesicDistances& geodesics,
                                                         const AnalysisProgress& progress) {
  const double r = options.radius;
  if (!(std::isfinite(r) && r > 0)) throw InputError("the virtual-edge search radius must be positive");
  if (!(std::isfinite(options.sameCurveArcRatio) && options.sameCurveArcRatio > 0))
    throw InputError("the same-curve arc ratio must be positive");
  const GeodesicDistances distance = geodesics ? geodesics : euclideanDistances();
  const std::vector<RodNode>& nodes = model.nodes();
  const int n = static_cast<int>(nodes.size());

  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  const auto cellOf = [&](const Eigen::Vector3d& x, long c[3]) {
    for (int k = 0; k < 3; ++k) c[k] = std::lround(std::floor(x[k] / r));
  };
  for (int i = 0; i < n; ++i) {
    long c[3];
    cellOf(nodes[i].rest, c);
    grid[cellKey(c[0], c[1], c[2])].push_back(i);
  }

  // Candidate pairs first (cheap), then all their geodesics in one batch.
  std::vector<GeodesicQuery> queries;
  std::vector<int> sourceNode;
  std::vector<std::vector<int>> targetNodes;
  std::vector<int> targets;
  for (int i = 0; i < n; ++i) {
    targets.clear();
    long c[3];
    cellOf(nodes[i].rest, c);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(cellKey(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if (j <= i) continue;
            const double d = (nodes[j].rest - nodes[i].rest).norm();
            if (d > r || d == 0.0) continue;
            if (nodes[i].body >= 0 && nodes[i].body == nodes[j].body) continue;  // one rigid piece
            if (nodes[i].site.curve == nodes[j].site.curve &&
                model.arcDistance(i, j) < options.sameCurveArcRatio * d)
              continue;
            targets.push_back(j);
          }
        }
    if (targets.empty()) continue;
    std::sort(targets.begin(), targets.end());
    GeodesicQuery q;
    q.source = {nodes[i].site, nodes[i].rest};
    for (int j : targets) q.targets.push_back({nodes[j].site, nodes[j].rest});
    queries.push_back(std::move(q));
    sourceNode.push_back(i);
    targetNodes.push_back(targets);
  }
  if (!distance(queries, progress)) return std::nullopt;

  std::vector<VirtualEdge> edges;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const int i = sourceNode[q];
    const std::vector<double>& out = queries[q].distances;
    if (out.size() != targetNodes[q].size()) throw InputError("the geodesic distances are missing for some targets");
    for (std::size_t k = 0; k < out.size(); ++k) {
      const int j = targetNodes[q][k];
      const double d = (nodes[j].rest - nodes[i].rest).norm();
      if (!std::isfinite(out[k]) || out[k] < 0) {
        std::ostringstream s;
        s << "geodesic distance between nodes " << i << " and " << j << " is " << out[k];
        throw InputError(s.str());
      }
      // A geodesic is never shorter than the chord; approximate ones can be.
      edges.push_back({i, j, d, std::max(out[k], d)});
    }
  }
  if (progress && !progress(1.0)) return std::nullopt;
  return edges;
}

double strainRate(const VirtualEdge& e, const std::vector<Eigen::Vector3d>& rest,
                  const std::vector<Eigen::Vector3d>& u) {
  const Eigen::Vector3d d = rest[e.b] - rest[e.a];
  return d.dot(u[e.b] - u[e.a]) / (e.length * e.geodesic);
}

double edgeStrain(const VirtualEdge& e, const RodState& s) {
  return ((s.positions[e.b] - s.positions[e.a]).norm() - e.length) / e.geodesic;
}

VirtualEdgeScores scoreVirtualEdges(const RodModel& model, const std::vector<VirtualEdge>& edges,
                                    const ModalAnalysis& modes, ModeScaling scaling) {
  VirtualEdgeScores s;
  s.edge.assign(edges.size(), 0.0);
  s.mode.assign(edges.size(), -1);
  s.node.assign(model.nodes().size(), 0.0);
  std::vector<Eigen::Vector3d> rest;
  for (const RodNode& n : model.nodes()) rest.push_back(n.rest);
  const Eigen::VectorXd mass = model.lumpedMass();
  for (int m = 0; m < modes.modes.cols(); ++m) {
    double factor = 1.0;
    if (scaling == ModeScaling::UnitEnergy) {
      // u^T K u = lambda u^T M u; a mechanism (lambda ~ 0) is held at the zero threshold.
      const Eigen::VectorXd v = modes.modes.col(m);
      const double lambda = std::max(modes.eigenvalues[m], 1e-12 * modes.stiffnessScale);
      factor = std::sqrt(2.0 / (lambda * v.dot(mass.cwiseProduct(v))));
    }
    const std::vector<Eigen::Vector3d> u = nodeDisplacements(model, factor * modes.modes.col(m));
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const double rate = std::abs(strainRate(edges[e], rest, u));
      if (rate > s.edge[e]) {
        s.edge[e] = rate;
        s.mode[e] = m;
      }
    }
  }
  for (std::size_t e = 0; e < edges.size(); ++e) {
    s.node[edges[e].a] = std::max(s.node[edges[e].a], s.edge[e]);
    s.node[edges[e].b] = std::max(s.node[edges[e].b], s.edge[e]);
    s.peak = std::max(s.peak, s.edge[e]);
    s.mean += s.edge[e];
  }
  if (!edges.empty()) s.mean /= static_cast<double>(edges.size());
  return s;
}

std::vector<WeakSpot> rankWeakSpots(const RodModel& model, const std::vector<VirtualEdge>& edges,
                                    const VirtualEdgeScores& scores, int count, double separation) {
  std::vector<int> order(edges.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return scores.edge[x] > scores.edge[y]; });
  std::vector<WeakSpot> spots;
  for (int e : order) {
    if (static_cast<int>(spots.size()) >= count) break;
    const RodNode &a = model.nodes()[edges[e].a], &b = model.nodes()[edges[e].b];
    const Eigen::Vector3d mid = 0.5 * (a.rest + b.rest);
    const bool near = std::any_of(spots.begin(), spots.end(),
                                  [&](const WeakSpot& w) { return (w.location - mid).norm() < separation; });
    if (near) continue;
    spots.push_back({e, scores.edge[e], scores.mode[e], mid, a.site, b.site});
  }
  return spots;
}

}  // namespace cw::core
