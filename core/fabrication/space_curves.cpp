#include "core/fabrication/space_curves.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>

namespace cw::core {
namespace {

using Eigen::Vector3d;

constexpr double kCentripetal = 0.5;  // knot exponent: no cusps or self-loops within a span
constexpr int kMaxSubdivisionDepth = 20;
/** Points closer than this fraction of the curve's extent count as one (knots must differ). */
constexpr double kCoincidentFraction = 1e-12;

double distanceToSegment(const Vector3d& x, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (x - (a + t * ab)).norm();
}

std::vector<Vector3d> withoutRepeats(const std::vector<Vector3d>& points, bool closed) {
  double extent = 0.0;
  for (const Vector3d& p : points) {
    if (!p.allFinite()) throw InputError("a curve point is not finite");
    extent = std::max(extent, (p - points.front()).norm());
  }
  const double eps = std::max(extent, 1.0) * kCoincidentFraction;
  std::vector<Vector3d> out;
  for (const Vector3d& p : points)
    if (out.empty() || (p - out.back()).norm() > eps) out.push_back(p);
  while (closed && out.size() > 1 && (out.back() - out.front()).norm() <= eps) out.pop_back();
  return out;
}

struct Span {
  Vector3d p0, p1, p2, p3;
  Vector3d at(double s) const { return catmullRomPoint(p0, p1, p2, p3, s); }
};

/** Appends the points of (s0, s1] of the span, subdividing until every chord is within tol. */
void subdivide(const Span& span, double s0, const Vector3d& c0, double s1, const Vector3d& c1, double tol,
               int depth, std::vector<Vector3d>& out) {
  const double ds = s1 - s0;
  // Three probes: a single midpoint misses an S-shaped span whose middle lies on the chord.
  const Vector3d q1 = span.at(s0 + 0.25 * ds), qm = span.at(s0 + 0.5 * ds), q3 = span.at(s0 + 0.75 * ds);
  const double err = std::max({distanceToSegment(q1, c0, c1), distanceToSegment(qm, c0, c1),
                               distanceToSegment(q3, c0, c1)});
  if (err <= tol || depth >= kMaxSubdivisionDepth) {
    out.push_back(c1);
    return;
  }
  const double sm = s0 + 0.5 * ds;
  subdivide(span, s0, c0, sm, qm, tol, depth + 1, out);
  subdivide(span, sm, qm, s1, c1, tol, depth + 1, out);
}

}  // namespace

Vector3d catmullRomPoint(const Vector3d& p0, const Vector3d& p1, const Vector3d& p2, const Vector3d& p3, double s) {
  // Barry and Goldman's pyramid with centripetal knots.
  const double t0 = 0.0;
  const double t1 = t0 + std::pow((p1 - p0).norm(), kCentripetal);
  const double t2 = t1 + std::pow((p2 - p1).norm(), kCentripetal);
  const double t3 = t2 + std::pow((p3 - p2).norm(), kCentripetal);
  const double t = t1 + s * (t2 - t1);
  const Vector3d a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
  const Vector3d a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
  const Vector3d a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
  const Vector3d b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
  const Vector3d b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
  return ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
}

std::vector<Vector3d> resampleCatmullRom(const std::vector<Vector3d>& points, bool closed, double tolerance) {
  if (!(std::isfinite(tolerance) && tolerance > 0)) throw InputError("the chord tolerance must be positive");
  const std::vector<Vector3d> p = withoutRepeats(points, closed);
  const int n = static_cast<int>(p.size());
  if (n <= 1) return p;
  if (n == 2 && closed) return p;  // a closed curve of two points is the segment there and back
  // Neighbours beyond an open end are reflections, so the end tangent follows the last chord.
  auto point = [&](int i) -> Vector3d {
    if (closed) return p[static_cast<std::size_t>((i % n + n) % n)];
    if (i < 0) return 2 * p[0] - p[1];
    if (i >= n) return 2 * p[static_cast<std::size_t>(n - 1)] - p[static_cast<std::size_t>(n - 2)];
    return p[static_cast<std::size_t>(i)];
  };
  std::vector<Vector3d> out{p[0]};
  const int spans = closed ? n : n - 1;
  for (int i = 0; i < spans; ++i) {
    const Span span{point(i - 1), point(i), point(i + 1), point(i + 2)};
    subdivide(span, 0.0, span.p1, 1.0, span.p2, tolerance, 0, out);
  }
  if (closed) out.pop_back();  // the last span ends where the first began
  return out;
}

void appendCurveCapsules(const SpaceCurve& curve, int curveIndex, std::vector<Capsule>& out) {
  const auto& p = curve.points;
  if (p.empty()) return;
  if (p.size() == 1) {
    out.push_back({p[0], p[0], curve.radius, curveIndex});
    return;
  }
  const std::size_t segments = curve.closed ? p.size() : p.size() - 1;
  for (std::size_t i = 0; i < segments; ++i)
    out.push_back({p[i], p[(i + 1) % p.size()], curve.radius, curveIndex});
}

}  // namespace cw::core
