#include "core/solver/curve_model.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace cw::core {

double RestShape::voronoiLength(int i) const {
  const int n = vertexCount();
  const double before = (i > 0) ? edgeLengths[i - 1] : (closed ? edgeLengths[n - 1] : 0.0);
  const double after = (i < edgeCount()) ? edgeLengths[i] : 0.0;
  return 0.5 * (before + after);
}

RestShape makeRestShape(const std::vector<Eigen::Vector2d>& polyline, bool closed) {
  const int n = static_cast<int>(polyline.size());
  if (n < 3)
    throw InputError("a curve needs at least 3 vertices (got " + std::to_string(n) + ")");
  Eigen::Vector2d lo = polyline[0], hi = polyline[0];
  for (int i = 0; i < n; ++i) {
    if (!polyline[i].allFinite())
      throw InputError("curve vertex " + std::to_string(i) + " has a non-finite coordinate");
    lo = lo.cwiseMin(polyline[i]);
    hi = hi.cwiseMax(polyline[i]);
  }
  const double extent = (hi - lo).norm();
  RestShape r;
  r.closed = closed;
  const int edges = closed ? n : n - 1;
  std::vector<Eigen::Vector2d> e(edges);
  for (int i = 0; i < edges; ++i) {
    e[i] = polyline[(i + 1) % n] - polyline[i];
    const double len = e[i].norm();
    if (!(len > 1e-12 * extent))
      throw InputError("curve edge " + std::to_string(i) + " (vertices " + std::to_string(i) + " and " +
                       std::to_string((i + 1) % n) + ") has zero rest length" +
                       (closed && i == edges - 1 ? "; a closed curve must not repeat its first vertex" : ""));
    r.edgeLengths.push_back(len);
  }
  r.curvatures.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (!closed && (i == 0 || i == n - 1)) continue;
    const Eigen::Vector2d& a = e[(i - 1 + edges) % edges];
    const Eigen::Vector2d& b = e[i];
    const double cross = a.x() * b.y() - a.y() * b.x();
    const double denom = a.norm() * b.norm() + a.dot(b);
    // denom = |a||b| (1 + cos phi): zero when the polyline doubles back on itself.
    if (!(denom > 1e-12 * a.norm() * b.norm()))
      throw InputError("curve turns back on itself at vertex " + std::to_string(i) + " (infinite curvature)");
    r.curvatures[i] = 2.0 * cross / denom;
  }
  r.arcLength.assign(n, 0.0);
  for (int i = 1; i < n; ++i) r.arcLength[i] = r.arcLength[i - 1] + r.edgeLengths[i - 1];
  r.length = r.arcLength[n - 1] + (closed ? r.edgeLengths[n - 1] : 0.0);
  return r;
}

RestShape makeRestShape(const std::vector<double>& edgeLengths, const std::vector<double>& curvatures, bool closed) {
  const int n = static_cast<int>(curvatures.size());
  if (n < 3) throw InputError("a curve needs at least 3 vertices (got " + std::to_string(n) + ")");
  if (static_cast<int>(edgeLengths.size()) != (closed ? n : n - 1))
    throw InputError("a " + std::string(closed ? "closed" : "open") + " curve with " + std::to_string(n) +
                     " vertices has " + std::to_string(closed ? n : n - 1) + " edges, not " +
                     std::to_string(edgeLengths.size()));
  for (std::size_t e = 0; e < edgeLengths.size(); ++e)
    if (!std::isfinite(edgeLengths[e]) || edgeLengths[e] <= 0)
      throw InputError("curve edge " + std::to_string(e) + " has zero or invalid rest length");
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(curvatures[i])) throw InputError("curve vertex " + std::to_string(i) + " has a non-finite rest curvature");
  RestShape r;
  r.closed = closed;
  r.edgeLengths = edgeLengths;
  r.curvatures = curvatures;
  if (!closed) r.curvatures.front() = r.curvatures.back() = 0.0;
  r.arcLength.assign(n, 0.0);
  for (int i = 1; i < n; ++i) r.arcLength[i] = r.arcLength[i - 1] + r.edgeLengths[i - 1];
  r.length = r.arcLength[n - 1] + (closed ? r.edgeLengths[n - 1] : 0.0);
  return r;
}

CurveLocation locateOnCurve(const RestShape& rest, double t) {
  const int edges = rest.edgeCount();
  if (rest.closed) {
    t = std::fmod(t, rest.length);
    if (t < 0) t += rest.length;
  }
  t = std::clamp(t, 0.0, rest.length);
  // Last vertex whose arc length is <= t; the closing edge starts at vertex n - 1.
  auto it = std::upper_bound(rest.arcLength.begin(), rest.arcLength.end(), t);
  int e = static_cast<int>(it - rest.arcLength.begin()) - 1;
  e = std::clamp(e, 0, edges - 1);
  const double w = std::clamp((t - rest.arcLength[e]) / rest.edgeLengths[e], 0.0, 1.0);
  return {e, w};
}

}  // namespace cw::core
