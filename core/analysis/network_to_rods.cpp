#include "core/analysis/network_to_rods.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

namespace cw::core {

SurfacePoint NetworkRods::nearestSurfacePoint(const RodSite& site) const {
  const std::vector<double>& s = arcLength.at(site.curve);
  const std::vector<SurfacePoint>& p = surfacePoints.at(site.curve);
  const double length = input.curveLength(site.curve);
  const bool closed = input.curves[site.curve].closed;
  double t = closed ? std::fmod(std::fmod(site.t, length) + length, length) : std::clamp(site.t, 0.0, length);
  const auto it = std::upper_bound(s.begin(), s.end(), t);
  const int i = std::max(0, static_cast<int>(it - s.begin()) - 1);
  const int n = static_cast<int>(p.size());
  const bool last = i + 1 >= n;
  const double next = last ? length : s[i + 1];
  const int j = last ? (closed ? 0 : i) : i + 1;
  return t - s[i] <= next - t ? p[i] : p[j];
}

double NetworkRods::restArcLength(const RodSite& site) const {
  const std::vector<double>& s = arcLength.at(site.curve);
  const RestShape& rest = restShapes.at(site.curve);
  const double length = input.curveLength(site.curve);
  const bool closed = input.curves[site.curve].closed;
  const double t = closed ? std::fmod(std::fmod(site.t, length) + length, length) : std::clamp(site.t, 0.0, length);
  const int edges = rest.edgeCount();
  const int e = std::clamp(static_cast<int>(std::upper_bound(s.begin(), s.end(), t) - s.begin()) - 1, 0, edges - 1);
  const double end = e + 1 < static_cast<int>(s.size()) ? s[e + 1] : length;
  const double w = std::clamp((t - s[e]) / (end - s[e]), 0.0, 1.0);
  return rest.arcLength[e] + w * rest.edgeLengths[e];
}

std::vector<Connection> contactsToConnections(const NetworkRods& rods, const std::vector<RodContact>& contacts) {
  std::vector<Connection> out;
  for (const RodContact& c : contacts) {
    Connection conn;
    conn.curveA = c.a.curve;
    conn.tA = rods.restArcLength(c.a);
    conn.curveB = c.b.curve;
    conn.tB = rods.restArcLength(c.b);
    out.push_back(conn);
  }
  return out;
}

NetworkRods networkToRods(const Network& network, const EmbeddingSurface& surface, const NetworkRodOptions& options) {
  if (!(std::isfinite(options.millimetresPerUnit) && options.millimetresPerUnit > 0))
    throw InputError("the model scale (millimetres per unit) must be positive");
  if (!(std::isfinite(options.rodRadius) && options.rodRadius >= 0))
    throw InputError("the rod radius must be zero (from the network) or positive");
  if (network.curveCount() == 0) throw InputError("the network has no curves to analyse");
  const double mm = options.millimetresPerUnit;
  NetworkRods out;
  out.millimetresPerUnit = mm;
  out.input.material = options.material;
  out.input.rodRadius = options.rodRadius > 0 ? options.rodRadius : network.parameters().rodRadius * mm;

  for (int c = 0; c < network.curveCount(); ++c) {
    const EmbeddedCurve& curve = network.curve(c);
    for (std::size_t i = 0; i < curve.points.size(); ++i) {
      std::ostringstream what;
      what << "curve " << c << ", vertex " << i;
      network.checkSurfacePoint(curve.points[i], what.str());
    }
    std::vector<SurfaceEval> evals(curve.points.size());
    surface.evaluate(curve.points, evals);
    Polyline3 line;
    line.closed = curve.rest.closed;
    std::vector<double> s;
    for (std::size_t i = 0; i < evals.size(); ++i) {
      line.points.push_back(mm * evals[i].x);
      line.normals.push_back(evals[i].normal.normalized());
      s.push_back(i == 0 ? 0.0 : s.back() + (line.points[i] - line.points[i - 1]).norm());
    }
    out.input.curves.push_back(std::move(line));
    out.surfacePoints.push_back(curve.points);
    out.restShapes.push_back(curve.rest);
    out.arcLength.push_back(std::move(s));
  }

  // Connections sit at rest arc length; the rods need arc length along their 3D polylines.
  const auto site = [&](int c, double t) {
    const EmbeddedCurve& curve = network.curve(c);
    const CurveLocation loc = locateOnCurve(curve.rest, t);
    const int a = curve.rest.edgeStart(loc.edge), b = curve.rest.edgeEnd(loc.edge);
    const Polyline3& line = out.input.curves[c];
    return RodSite{c, out.arcLength[c][a] + loc.weight * (line.points[b] - line.points[a]).norm()};
  };
  for (const Connection& conn : network.connections())
    out.input.junctions.push_back({{site(conn.curveA, conn.tA), site(conn.curveB, conn.tB)}});
  validateRodInput(out.input);
  return out;
}

namespace {

/** Both heat methods answer the same batch question (one source, its targets) the same way. */
template <class Engine>
GeodesicDistances batchGeodesics(const NetworkRods& rods, const Engine& geodesics, int threads) {
  if (threads < 0) throw InputError("the geodesic thread count must be 0 (all cores) or positive");
  const int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return [&rods, &geodesics, n](std::vector<GeodesicQuery>& queries, const AnalysisProgress& progress) {
    std::vector<SurfacePoint> from;
    std::vector<std::vector<SurfacePoint>> to(queries.size());
    for (std::size_t q = 0; q < queries.size(); ++q) {
      from.push_back(rods.nearestSurfacePoint(queries[q].source.site));
      for (const GeodesicEnd& t : queries[q].targets) to[q].push_back(rods.nearestSurfacePoint(t.site));
    }
    // One heat solve per source: the heat method's distance from a set of sources is not the
    // distance from each of them, so sources cannot share a solve.
    const auto d = geodesics.distancesFromEach(from, to, n, progress);
    if (d.size() != queries.size()) return false;  // cancelled
    for (std::size_t q = 0; q < queries.size(); ++q) {
      queries[q].distances.resize(d[q].size());
      for (std::size_t k = 0; k < d[q].size(); ++k) queries[q].distances[k] = rods.millimetresPerUnit * d[q][k];
    }
    return true;
  };
}

}  // namespace

GeodesicDistances surfaceGeodesics(const NetworkRods& rods, const GeodesicDistance& geodesics, int threads) {
  return batchGeodesics(rods, geodesics, threads);
}

GeodesicDistances surfaceGeodesics(const NetworkRods& rods, const HeatGeodesics& geodesics, int threads) {
  return batchGeodesics(rods, geodesics, threads);
}

}  // namespace cw::core
