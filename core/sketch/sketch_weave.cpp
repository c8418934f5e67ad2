#include "core/sketch/sketch_weave.h"

#include "core/util/closest_segments.h"
#include "core/util/input_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

namespace cw::core {
namespace {

/** Curve samples per span for the crossing search; the closest pair is then refined. */
constexpr int kCrossingSamplesPerSpan = 8;
constexpr int kCrossingRefinements = 4;
/** Stroke segments either side of a candidate searched when refining it. */
constexpr std::size_t kStrokeWindow = 6;
/** Two constraints this much further apart than the stroke runs between them would fold it. */
constexpr double kFoldChordRatio = 3.0;

struct Nearest {
  double distance = 0;
  double at = 0;  ///< parameter (curve) or arc fraction (stroke) of the nearest point
};

/** Nearest point of segment [a, b] to p, as the fraction along it. */
double segmentFraction(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = b - a;
  const double len2 = d.squaredNorm();
  return len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
}

/** Newton on |c(t) - q|^2 from t, kept within half a span. */
double refineOnCurve(const SketchCurve& c, double t, const Eigen::Vector3d& q) {
  const double lo = t - 0.5, hi = t + 0.5;
  for (int it = 0; it < 8; ++it) {
    const Eigen::Vector3d r = c.point(t) - q, d1 = c.derivative(t, 1), d2 = c.derivative(t, 2);
    const double h = d1.squaredNorm() + r.dot(d2);
    if (h <= 0) break;
    double next = std::clamp(t - r.dot(d1) / h, lo, hi);
    if (!c.closed) next = std::clamp(next, 0.0, c.parameterEnd());
    if (std::abs(next - t) < 1e-14) break;
    t = next;
  }
  return c.normalised(t);
}

/** Nearest point on the stroke's segments around point k. */
Nearest nearestOnStroke(const PreparedStroke& s, std::size_t k, const Eigen::Vector3d& p) {
  const std::size_t n = s.points.size();
  const std::size_t segments = s.closed ? n : n - 1;
  Nearest best{std::numeric_limits<double>::infinity(), 0};
  const std::size_t first = k > kStrokeWindow ? k - kStrokeWindow : 0;
  for (std::size_t i = first; i < std::min(segments, k + kStrokeWindow); ++i) {
    const std::size_t j = (i + 1) % n;
    const double f = segmentFraction(s.points[i], s.points[j], p);
    const double d = (s.points[i] + f * (s.points[j] - s.points[i]) - p).norm();
    const double uj = j == 0 ? 1.0 : s.u[j];
    if (d < best.distance) best = {d, s.u[i] + f * (uj - s.u[i])};
  }
  return best;
}

Eigen::Vector3d strokePoint(const PreparedStroke& s, double u) {
  auto it = std::upper_bound(s.u.begin(), s.u.end(), u);
  const std::size_t i = it == s.u.begin() ? 0 : static_cast<std::size_t>(it - s.u.begin()) - 1;
  const std::size_t j = (i + 1) % s.points.size();
  const double uj = j == 0 ? 1.0 : s.u[j];
  const double w = uj > s.u[i] ? std::clamp((u - s.u[i]) / (uj - s.u[i]), 0.0, 1.0) : 0.0;
  return (1 - w) * s.points[i] + w * s.points[j];
}

/** The stroke's passes near one curve: the closest stroke point of each run of points within
 *  reach, then the closest pair refined by alternating projections. */
void crossingsWith(const SketchCurve& curve, int index, const PreparedStroke& s, double reach,
                   std::vector<StrokeCrossing>& out) {
  const std::vector<Eigen::Vector3d> poly = sampleCurve(curve, kCrossingSamplesPerSpan);
  const std::size_t segs = curve.closed ? poly.size() : poly.size() - 1;
  // Segment against segment: sparse stroke points may straddle a curve further than reach.
  const std::size_t n = s.points.size();
  const std::size_t strokeSegs = s.closed ? n : n - 1;
  std::vector<Nearest> near(strokeSegs);
  std::vector<double> nearU(strokeSegs, 0.0);
  for (std::size_t k = 0; k < strokeSegs; ++k) {
    const Eigen::Vector3d& p0 = s.points[k];
    const Eigen::Vector3d& p1 = s.points[(k + 1) % n];
    const double u1 = k + 1 < n ? s.u[k + 1] : 1.0;
    Nearest best{std::numeric_limits<double>::infinity(), 0};
    for (std::size_t i = 0; i < segs; ++i) {
      const Eigen::Vector3d& a = poly[i];
      const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
      double f = 0, g = 0;
      closestSegmentParameters(p0, p1, a, b, f, g);
      const double d = (p0 + f * (p1 - p0) - (a + g * (b - a))).norm();
      if (d < best.distance) {
        best = {d, (static_cast<double>(i) + g) / kCrossingSamplesPerSpan};
        nearU[k] = s.u[k] + f * (u1 - s.u[k]);
      }
    }
    near[k] = best;
  }
  // Runs of stroke points within reach; on a closed stroke a run across its start is one run.
  std::vector<std::size_t> best;
  for (std::size_t k = 0; k < near.size();) {
    if (near[k].distance > reach) {
      ++k;
      continue;
    }
    std::size_t bestK = k;
    for (; k < near.size() && near[k].distance <= reach; ++k)
      if (near[k].distance < near[bestK].distance) bestK = k;
    best.push_back(bestK);
  }
  if (s.closed && best.size() > 1 && near.front().distance <= reach && near.back().distance <= reach) {
    if (near[best.back()].distance < near[best.front()].distance) best.front() = best.back();
    best.pop_back();
  }
  for (std::size_t bestK : best) {
    double t = near[bestK].at, u = nearU[bestK];
    Eigen::Vector3d q = strokePoint(s, u);
    for (int it = 0; it < kCrossingRefinements; ++it) {
      t = refineOnCurve(curve, t, q);
      const Nearest back = nearestOnStroke(s, bestK, curve.point(t));
      u = back.at;
      q = strokePoint(s, u);
    }
    const Eigen::Vector3d x = curve.point(t);
    const double d = (x - q).norm();
    if (d <= reach) out.push_back({index, t, u, d, x});
  }
}

/** Crossings closer together than the weave distance meet the stroke at one place: at a
 *  connection of their curves when there is one (the stroke then joins that junction),
 *  otherwise only the closest is kept. */
std::vector<std::vector<StrokeCrossing>> clusterCrossings(const Sketch& sketch, std::vector<StrokeCrossing> all,
                                                          double reach, bool closed) {
  std::sort(all.begin(), all.end(), [](const StrokeCrossing& a, const StrokeCrossing& b) { return a.u < b.u; });
  std::vector<std::vector<StrokeCrossing>> clusters;
  for (const StrokeCrossing& c : all) {
    if (!clusters.empty() && (clusters.back().front().point - c.point).norm() <= reach) clusters.back().push_back(c);
    else clusters.push_back({c});
  }
  if (closed && clusters.size() > 1 && (clusters.back().front().point - clusters.front().front().point).norm() <= reach) {
    clusters.front().insert(clusters.front().end(), clusters.back().begin(), clusters.back().end());
    clusters.pop_back();
  }
  for (auto& cluster : clusters) {
    if (cluster.size() == 1) continue;
    // Is the closest crossing's curve connected to the others here?
    std::sort(cluster.begin(), cluster.end(),
              [](const StrokeCrossing& a, const StrokeCrossing& b) { return a.distance < b.distance; });
    std::vector<StrokeCrossing> joined{cluster.front()};
    for (std::size_t i = 1; i < cluster.size(); ++i)
      for (const SketchConnection& k : sketch.connections) {
        const bool ab = k.a == cluster.front().curve && k.b == cluster[i].curve;
        const bool ba = k.b == cluster.front().curve && k.a == cluster[i].curve;
        if (!ab && !ba) continue;
        const double tFront = ab ? k.ta : k.tb, tOther = ab ? k.tb : k.ta;
        const Eigen::Vector3d junction = sketch.curves[static_cast<std::size_t>(cluster.front().curve)].point(tFront);
        if ((junction - cluster.front().point).norm() > reach) continue;
        joined.front().t = tFront;
        joined.front().point = junction;
        StrokeCrossing other = cluster[i];
        other.t = tOther;
        other.point = junction;
        joined.push_back(other);
        break;
      }
    cluster = std::move(joined);
  }
  return clusters;
}

std::string curveList(const std::vector<int>& curves) {
  std::string s;
  for (std::size_t i = 0; i < curves.size(); ++i) s += (i ? (i + 1 == curves.size() ? " and " : ", ") : "") + std::to_string(curves[i]);
  return s;
}

/** Refuses a weave whose constraints would fold the curve back: two constraints much further
 *  apart than the stroke between them, or the fitted curve running against the stroke. */
void checkFold(const PreparedStroke& s, const StrokeFit& fit, const std::vector<std::vector<StrokeCrossing>>& clusters) {
  const auto refuse = [](const std::vector<int>& curves) {
    throw InputError("weaving the stroke into curves " + curveList(curves) +
                     " would fold it back on itself: it meets them too close together along its length");
  };
  for (std::size_t j = 1; j < clusters.size(); ++j) {
    const StrokeCrossing& a = clusters[j - 1].front();
    const StrokeCrossing& b = clusters[j].front();
    const double along = (b.u - a.u) * s.length;
    if ((b.point - a.point).norm() > kFoldChordRatio * along + 1e-12 * s.length) refuse({a.curve, b.curve});
  }
  const std::size_t n = s.points.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!s.closed && (k == 0 || k + 1 == n)) continue;
    const Eigen::Vector3d dir = s.points[(k + 1) % n] - s.points[(k + n - 1) % n];
    if (fit.curve.derivative(fit.pointParams[k], 1).dot(dir) < 0) {
      std::vector<int> curves;
      for (const auto& c : clusters) curves.push_back(c.front().curve);
      refuse(curves);
    }
  }
}

/** One piece of a stroke fitted and woven into the original curves; `join`, when given, is
 *  where the previous piece ended (its start is held there and crossings near it dropped). */
struct WovenPiece {
  StrokeFit fit;
  std::vector<std::vector<StrokeCrossing>> clusters;
};

WovenPiece weavePiece(const Sketch& sketch, const PreparedStroke& piece, const StrokeOptions& options,
                      const std::optional<Eigen::Vector3d>& join) {
  WovenPiece w;
  if (options.weaveDistance > 0)
    w.clusters = clusterCrossings(sketch, findCrossings(sketch, piece, options.weaveDistance), options.weaveDistance,
                                  piece.closed);
  if (join)
    std::erase_if(w.clusters, [&](const auto& c) { return (c.front().point - *join).norm() <= options.weaveDistance; });
  std::vector<StrokeConstraint> constraints;
  for (const auto& c : w.clusters) constraints.push_back({c.front().u, c.front().point});
  if (join) constraints.push_back({0.0, *join});
  w.fit = fitStroke(piece, constraints, options.fitTolerance, options.pointerNoise);
  checkFold(piece, w.fit, w.clusters);
  return w;
}

/** Appends the stroke's curves (one per piece between corners, joined there), woven into the
 *  sketch's curves. */
StrokeResult weave(const Sketch& sketch, const PreparedStroke& stroke, const StrokeOptions& options) {
  const std::vector<PreparedStroke> pieces = splitAtCorners(stroke);
  StrokeResult r;
  r.sketch = sketch;
  std::set<int> woven;
  std::optional<Eigen::Vector3d> join;
  for (const PreparedStroke& piece : pieces) {
    const WovenPiece w = weavePiece(sketch, piece, options, join);
    const int index = static_cast<int>(r.sketch.curves.size());
    if (join) r.sketch.connections.push_back({index - 1, r.sketch.curves.back().parameterEnd(), index, 0.0});
    r.sketch.curves.push_back(w.fit.curve);
    r.added.push_back(index);
    for (std::size_t j = 0; j < w.clusters.size(); ++j)
      for (const StrokeCrossing& c : w.clusters[j]) {
        r.sketch.connections.push_back({index, w.fit.constraintParams[j], c.curve, c.t});
        woven.insert(c.curve);
      }
    r.deviation = std::max(r.deviation, w.fit.deviation);
    join = w.fit.curve.point(w.fit.curve.parameterEnd());
  }
  if (stroke.closed && !stroke.corners.empty()) {
    // The last piece ends at the first one's start: held there exactly.
    SketchCurve& last = r.sketch.curves.back();
    const int firstIndex = r.added.front();
    last.control.back() = r.sketch.curves[static_cast<std::size_t>(firstIndex)].control.front();
    r.sketch.connections.push_back({r.added.back(), last.parameterEnd(), firstIndex, 0.0});
  }
  r.wovenInto.assign(woven.begin(), woven.end());
  return r;
}

/** Orders the mirrored partner's points like the first stroke's: reversed if drawn the other
 *  way, and for loops also turned to start where the first one does (the direction and shift
 *  with the least summed squared distance). */
void alignPartner(const std::vector<Eigen::Vector3d>& a, std::vector<Eigen::Vector3d>& b, bool closed) {
  const std::size_t n = b.size();
  double best = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> chosen = b;
  for (int reversed = 0; reversed < 2; ++reversed) {
    std::vector<Eigen::Vector3d> c = b;
    if (reversed) std::reverse(c.begin(), c.end());
    for (std::size_t shift = 0; shift < (closed ? n : 1); ++shift) {
      double sum = 0;
      for (std::size_t k = 0; k < n; ++k) sum += (a[k] - c[(k + shift) % n]).squaredNorm();
      if (sum < best) {
        best = sum;
        for (std::size_t k = 0; k < n; ++k) chosen[k] = c[(k + shift) % n];
      }
    }
  }
  b = std::move(chosen);
}

double closeDistanceFor(const std::vector<Eigen::Vector3d>& stroke, const StrokeOptions& options) {
  return options.weaveDistance > 0 ? options.weaveDistance : defaultWeaveDistance(stroke);
}

void checkOptions(const StrokeOptions& options) {
  if (!std::isfinite(options.weaveDistance) || options.weaveDistance < 0)
    throw InputError("the weave distance must be a finite number of at least 0");
  if (!(options.fitTolerance > 0) || !std::isfinite(options.fitTolerance))
    throw InputError("the fit tolerance must be a positive number");
  if (!(options.pointerNoise >= 0) || !std::isfinite(options.pointerNoise))
    throw InputError("the pointer noise must be a finite number of at least 0");
  if (options.symmetry) makePlane(options.symmetry->normal, options.symmetry->normal * options.symmetry->offset);
}

}  // namespace

std::vector<StrokeCrossing> findCrossings(const Sketch& sketch, const PreparedStroke& stroke, double reach) {
  Eigen::AlignedBox3d strokeBox;
  for (const Eigen::Vector3d& p : stroke.points) strokeBox.extend(p);
  std::vector<StrokeCrossing> out;
  for (std::size_t i = 0; i < sketch.curves.size(); ++i) {
    Eigen::AlignedBox3d box;  // a curve lies inside its control points' hull
    for (const Eigen::Vector3d& p : sketch.curves[i].control) box.extend(p);
    box.min().array() -= reach;
    box.max().array() += reach;
    if (!box.intersects(strokeBox)) continue;
    crossingsWith(sketch.curves[i], static_cast<int>(i), stroke, reach, out);
  }
  std::sort(out.begin(), out.end(), [](const StrokeCrossing& a, const StrokeCrossing& b) { return a.u < b.u; });
  return out;
}

double defaultWeaveDistance(const std::vector<Eigen::Vector3d>& stroke) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : stroke)
    if (p.allFinite()) box.extend(p);
  return box.isEmpty() ? 0.0 : kDefaultWeaveFraction * box.diagonal().norm();
}

bool strokeCrosses(const std::vector<Eigen::Vector3d>& stroke, const Plane& plane) {
  bool below = false, above = false;
  for (const Eigen::Vector3d& p : stroke) {
    const double d = plane.signedDistance(p);
    below = below || d < 0;
    above = above || d > 0;
  }
  return below && above;
}

StrokeResult addStroke(const Sketch& sketch, const std::vector<Eigen::Vector3d>& points, const StrokeOptions& options) {
  checkOptions(options);
  PreparedStroke stroke = prepareStroke(points, closeDistanceFor(points, options));
  if (!options.symmetry) {
    StrokeResult r = weave(sketch, stroke, options);
    validateSketch(r.sketch, "the drawn sketch");
    return r;
  }
  if (!strokeCrosses(stroke.points, *options.symmetry))
    throw InputError("the stroke does not cross the plane of symmetry: draw it across the plane, or draw a second "
                     "stroke on the other side for its mirror image");
  stroke = symmetricStroke(stroke, *options.symmetry);
  StrokeResult r = weave(sketch, stroke, options);
  // Unwoven, the curve is made symmetric exactly; woven, its constraints (symmetric when the
  // sketch is) come first.
  if (r.wovenInto.empty() && r.added.size() == 1)
    r.sketch.curves.back() = symmetrizedCurve(r.sketch.curves.back(), *options.symmetry);
  validateSketch(r.sketch, "the drawn sketch");
  return r;
}

StrokeResult addSymmetricPair(const Sketch& sketch, const std::vector<Eigen::Vector3d>& first,
                              const std::vector<Eigen::Vector3d>& second, const StrokeOptions& options) {
  checkOptions(options);
  if (!options.symmetry) throw InputError("a symmetric pair of strokes needs a plane of symmetry");
  const Plane& plane = *options.symmetry;
  const PreparedStroke a = prepareStroke(first, closeDistanceFor(first, options));
  const PreparedStroke b = prepareStroke(second, closeDistanceFor(second, options));
  if (a.closed != b.closed) throw InputError("a symmetric pair needs two open or two closed strokes");
  const auto side = [&](const PreparedStroke& s) {
    double sum = 0;
    for (const Eigen::Vector3d& p : s.points) sum += plane.signedDistance(p);
    return sum;
  };
  if (strokeCrosses(a.points, plane) || strokeCrosses(b.points, plane) || side(a) * side(b) >= 0)
    throw InputError("the two strokes of a symmetric pair must lie on either side of the plane of symmetry");
  const int count = static_cast<int>(std::max(a.points.size(), b.points.size()));
  const std::vector<Eigen::Vector3d> ra = resampleByArc(a.points, a.closed, count);
  std::vector<Eigen::Vector3d> rb = resampleByArc(b.points, b.closed, count);
  for (Eigen::Vector3d& p : rb) p = plane.reflect(p);
  alignPartner(ra, rb, a.closed);
  std::vector<Eigen::Vector3d> mean(ra.size());
  for (std::size_t k = 0; k < ra.size(); ++k) mean[k] = 0.5 * (ra[k] + rb[k]);
  StrokeOptions plain = options;
  plain.symmetry.reset();
  StrokeResult r = weave(sketch, preparedAs(mean, a.closed), plain);
  std::vector<Eigen::Vector3d> mirror(mean.size());
  for (std::size_t k = 0; k < mean.size(); ++k) mirror[k] = plane.reflect(mean[k]);
  StrokeResult r2 = weave(r.sketch, preparedAs(mirror, a.closed), plain);
  // Neither woven: make the second the first's exact mirror image.
  // Neither woven and fitted alike (as mirror images of one stroke they are, up to rounding):
  // the second becomes the first's exact mirror image.
  bool alike = r.wovenInto.empty() && r2.wovenInto.empty() && r.added.size() == r2.added.size();
  for (std::size_t i = 0; alike && i < r.added.size(); ++i)
    alike = r2.sketch.curves[static_cast<std::size_t>(r.added[i])].count() ==
            r2.sketch.curves[static_cast<std::size_t>(r2.added[i])].count();
  if (alike)
    for (std::size_t i = 0; i < r.added.size(); ++i)
      r2.sketch.curves[static_cast<std::size_t>(r2.added[i])] =
          mirroredCurve(r2.sketch.curves[static_cast<std::size_t>(r.added[i])], plane);
  r2.added.insert(r2.added.begin(), r.added.begin(), r.added.end());
  std::set<int> woven(r.wovenInto.begin(), r.wovenInto.end());
  woven.insert(r2.wovenInto.begin(), r2.wovenInto.end());
  for (int c : r.added) woven.erase(c);
  r2.wovenInto.assign(woven.begin(), woven.end());
  r2.deviation = std::max(r.deviation, r2.deviation);
  validateSketch(r2.sketch, "the drawn sketch");
  return r2;
}

}  // namespace cw::core
