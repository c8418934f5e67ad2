#include "core/solver/network_queries.h"

#include <algorithm>
#include <limits>

namespace cw::core {

std::vector<Eigen::Vector3d> curvePositions(const EmbeddingSurface& surface, const EmbeddedCurve& curve) {
  std::vector<SurfaceEval> evals(curve.points.size());
  surface.evaluate(curve.points, evals);
  std::vector<Eigen::Vector3d> out;
  out.reserve(evals.size());
  for (const auto& e : evals) out.push_back(e.x);
  return out;
}

std::vector<Eigen::Vector3d> liftedCurvePositions(const EmbeddingSurface& surface, const EmbeddedCurve& curve,
                                                  double lift) {
  std::vector<SurfaceEval> evals(curve.points.size());
  surface.evaluate(curve.points, evals);
  std::vector<Eigen::Vector3d> out;
  out.reserve(evals.size());
  for (const auto& e : evals) out.push_back(e.x + lift * e.normal);
  return out;
}

double nearestCurveParameter(const EmbeddedCurve& curve, const std::vector<Eigen::Vector3d>& positions,
                             const Eigen::Vector3d& q) {
  const RestShape& rest = curve.rest;
  double best = std::numeric_limits<double>::infinity(), bestT = 0.0;
  for (int e = 0; e < rest.edgeCount(); ++e) {
    const Eigen::Vector3d& a = positions[rest.edgeStart(e)];
    const Eigen::Vector3d& b = positions[rest.edgeEnd(e)];
    const Eigen::Vector3d d = b - a;
    const double w = d.squaredNorm() > 0 ? std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    const double dist = (a + w * d - q).squaredNorm();
    if (dist < best) {
      best = dist;
      bestT = rest.arcLength[e] + w * rest.edgeLengths[e];
    }
  }
  return std::min(bestT, rest.length);
}

int nearestCurveVertex(const std::vector<Eigen::Vector3d>& positions, const Eigen::Vector3d& q) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(positions.size()); ++i)
    if ((positions[i] - q).squaredNorm() < (positions[best] - q).squaredNorm()) best = i;
  return best;
}

Eigen::Vector3d pointAtParameter(const EmbeddedCurve& curve, const std::vector<Eigen::Vector3d>& positions, double t) {
  const CurveLocation loc = locateOnCurve(curve.rest, t);
  return (1 - loc.weight) * positions[curve.rest.edgeStart(loc.edge)] + loc.weight * positions[curve.rest.edgeEnd(loc.edge)];
}

std::vector<int> editNeighbourhood(const Network& network, const std::vector<std::vector<Eigen::Vector3d>>& positions,
                                   int curve, double distance) {
  std::vector<int> out;
  if (curve < 0 || curve >= network.curveCount()) return out;
  std::vector<char> take(network.curveCount(), 0);
  take[curve] = 1;
  for (const auto& k : network.connections()) {
    if (k.curveA == curve) take[k.curveB] = 1;
    if (k.curveB == curve) take[k.curveA] = 1;
  }
  const double d2 = distance * distance;
  for (int c = 0; c < network.curveCount(); ++c) {
    if (take[c]) continue;
    for (const auto& p : positions[curve]) {
      const bool near = std::any_of(positions[c].begin(), positions[c].end(),
                                    [&](const Eigen::Vector3d& q) { return (p - q).squaredNorm() <= d2; });
      if (near) {
        take[c] = 1;
        break;
      }
    }
  }
  for (int c = 0; c < network.curveCount(); ++c)
    if (take[c] && !network.isLocked(c)) out.push_back(c);
  return out;
}

std::optional<std::vector<int>> movedCurves(const Network& before, const Network& after) {
  if (before.faceCount() != after.faceCount() || before.curveCount() != after.curveCount() ||
      !(before.parameters() == after.parameters()) || before.connections() != after.connections() ||
      before.pins() != after.pins() || before.pulls() != after.pulls() || before.locked() != after.locked())
    return std::nullopt;
  std::vector<int> moved;
  for (int c = 0; c < before.curveCount(); ++c) {
    const EmbeddedCurve &a = before.curve(c), &b = after.curve(c);
    if (!(a.rest == b.rest) || a.targetScale != b.targetScale) return std::nullopt;
    if (a.points != b.points || a.scale != b.scale) moved.push_back(c);
  }
  return moved;
}

}  // namespace cw::core
