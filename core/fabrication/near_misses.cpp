// Near misses are the analysis's contacts (rod_contacts: runs of close segment pairs, one entry
// per run at its closest pair, runs through a junction skipped) with the printer's gap added to
// the touching distance, and each run judged by the radii of its own two curves.
#include "core/fabrication/near_misses.h"

#include "core/analysis/rod_contacts.h"
#include "core/util/closest_segments.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace cw::core {
namespace {

using Eigen::Vector3d;

/** A curve near itself: the two points must be farther apart along it than this many times
 *  the distance that matters (a tight bend is not a near miss). */
constexpr double kSelfArcFactor = M_PI;

/** The arc length along a polyline to its point nearest to x. */
double arcLengthNearest(const Polyline3& line, const Vector3d& x) {
  const auto& p = line.points;
  const std::size_t segments = line.closed ? p.size() : p.size() - 1;
  double best = INFINITY, bestT = 0.0, t = 0.0;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vector3d &a = p[i], &b = p[(i + 1) % p.size()];
    double s = 0.0, unused = 0.0;
    closestSegmentParameters(a, b, x, x, s, unused);
    const double len = (b - a).norm();
    if (const double d = (a + s * (b - a) - x).norm(); d < best) best = d, bestT = t + s * len;
    t += len;
  }
  return bestT;
}

/** The swept curves as rod input (curves too short to sweep are left out: `index` maps back). */
RodNetworkInput asRods(const std::vector<SpaceCurve>& curves, const std::vector<CurveJoint>& joints,
                       std::vector<int>& index) {
  RodNetworkInput in;
  in.rodRadius = 0.0;
  std::vector<int> slot(curves.size(), -1);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    if (curves[c].points.size() < (curves[c].closed ? 3u : 2u)) continue;
    slot[c] = static_cast<int>(in.curves.size());
    index.push_back(static_cast<int>(c));
    in.curves.push_back({curves[c].points, curves[c].closed, {}});
    in.rodRadius = std::max(in.rodRadius, curves[c].radius);
  }
  for (const CurveJoint& j : joints) {
    const int a = slot[static_cast<std::size_t>(j.curveA)], b = slot[static_cast<std::size_t>(j.curveB)];
    if (a < 0 || b < 0) continue;
    in.junctions.push_back({{{a, arcLengthNearest(in.curves[static_cast<std::size_t>(a)], j.a)},
                             {b, arcLengthNearest(in.curves[static_cast<std::size_t>(b)], j.b)}}});
  }
  return in;
}

}  // namespace

std::vector<NearMiss> findNearMisses(const std::vector<SpaceCurve>& curves, const std::vector<CurveJoint>& joints,
                                     double gapMm) {
  std::vector<int> index;
  const RodNetworkInput rods = asRods(curves, joints, index);
  if (rods.curves.empty()) return {};
  ContactOptions o;
  o.fusingDistance = 2 * rods.rodRadius + gapMm;  // the thickest pair; each run is judged below
  o.spacing = std::numeric_limits<double>::max();  // one per run
  o.minSelfArcSeparation = kSelfArcFactor * o.fusingDistance;
  std::vector<NearMiss> out;
  for (const RodContact& c : findContacts(rods, o)) {
    NearMiss m;
    m.curveA = index[static_cast<std::size_t>(c.a.curve)];
    m.curveB = index[static_cast<std::size_t>(c.b.curve)];
    m.tA = c.a.t;
    m.tB = c.b.t;
    m.pointA = rods.pointAt(c.a.curve, c.a.t);
    m.pointB = rods.pointAt(c.b.curve, c.b.t);
    m.centreDistance = c.distance;
    m.gap = c.distance - curves[static_cast<std::size_t>(m.curveA)].radius - curves[static_cast<std::size_t>(m.curveB)].radius;
    if (m.gap < gapMm) out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const NearMiss& a, const NearMiss& b) {
    return std::tie(a.gap, a.curveA, a.curveB, a.tA) < std::tie(b.gap, b.curveA, b.curveB, b.tA);
  });
  return out;
}

}  // namespace cw::core
