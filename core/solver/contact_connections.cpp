#include "core/solver/contact_connections.h"

#include "core/solver/network_queries.h"
#include "core/util/closest_segments.h"

#include <limits>
#include <set>
#include <utility>

namespace cw::core {

namespace {

struct Closest {
  double distance = std::numeric_limits<double>::infinity();
  double tA = 0, tB = 0;
};

/** Rest arc length at parameter s of edge e. */
double restAt(const EmbeddedCurve& c, int e, double s) {
  const double start = c.rest.arcLength[static_cast<std::size_t>(e)];
  return start + s * c.rest.edgeLengths[static_cast<std::size_t>(e)];
}

Closest closestPoints(const EmbeddedCurve& a, const std::vector<Eigen::Vector3d>& x, const EmbeddedCurve& b,
                      const std::vector<Eigen::Vector3d>& y) {
  Closest best;
  for (int i = 0; i < a.rest.edgeCount(); ++i)
    for (int j = 0; j < b.rest.edgeCount(); ++j) {
      const Eigen::Vector3d &p0 = x[a.rest.edgeStart(i)], &p1 = x[a.rest.edgeEnd(i)];
      const Eigen::Vector3d &q0 = y[b.rest.edgeStart(j)], &q1 = y[b.rest.edgeEnd(j)];
      double s = 0, t = 0;
      closestSegmentParameters(p0, p1, q0, q1, s, t);
      const double d = ((p0 + s * (p1 - p0)) - (q0 + t * (q1 - q0))).norm();
      if (d < best.distance) best = {d, restAt(a, i, s), restAt(b, j, t)};
    }
  return best;
}

/** Centre and radius of the points' bounding sphere (about their mean). */
std::pair<Eigen::Vector3d, double> bounds(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : x) c += p;
  c /= double(x.size());
  double r = 0;
  for (const auto& p : x) r = std::max(r, (p - c).norm());
  return {c, r};
}

}  // namespace

std::vector<Connection> contactConnections(const EmbeddingSurface& surface, const Network& network, double reach) {
  const int n = network.curveCount();
  std::vector<std::vector<Eigen::Vector3d>> x(n);
  std::vector<std::pair<Eigen::Vector3d, double>> sphere(n);
  for (int i = 0; i < n; ++i) {
    x[i] = curvePositions(surface, network.curve(i));
    sphere[i] = bounds(x[i]);
  }
  std::set<std::pair<int, int>> connected;
  for (const Connection& c : network.connections())
    connected.insert({std::min(c.curveA, c.curveB), std::max(c.curveA, c.curveB)});
  std::vector<Connection> out;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (connected.count({a, b})) continue;
      if ((sphere[a].first - sphere[b].first).norm() > sphere[a].second + sphere[b].second + reach) continue;
      const Closest c = closestPoints(network.curve(a), x[a], network.curve(b), x[b]);
      if (!(c.distance < reach)) continue;
      Connection k;
      k.curveA = a;
      k.tA = c.tA;
      k.curveB = b;
      k.tB = c.tB;
      out.push_back(k);
    }
  return out;
}

}  // namespace cw::core
