// The spline math is written here rather than taken from a library: the two curve kinds are a
// few lines each as cubic polynomials, and keeping them in power basis gives positions,
// tangents and exact Bezier export (SVG) from one representation.
#include "core/library/library_curve.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::core {
namespace {

using Eigen::Vector2d;

std::string curveLabel(const LibraryCurve& c) { return "curve '" + c.name + "'"; }

// Knot interval of the centripetal parameterisation (alpha = 1/2). A zero-length step (a
// repeated point) would divide by zero; a tiny interval makes that point's tangent vanish.
double centripetalStep(const Vector2d& p, const Vector2d& q) {
  return std::max(std::sqrt((q - p).norm()), 1e-12);
}

}  // namespace

const char* splineTypeName(SplineType type) {
  return type == SplineType::BSpline ? "bspline" : "catmull-rom";
}

SplineType splineTypeFromName(const std::string& name) {
  if (name == "bspline") return SplineType::BSpline;
  if (name == "catmull-rom") return SplineType::CatmullRom;
  throw InputError("unknown spline type '" + name + "' (expected 'bspline' or 'catmull-rom')");
}

void validateCurve(const LibraryCurve& curve) {
  if (curve.name.empty()) throw InputError("a library curve needs a name");
  for (std::size_t i = 0; i < curve.controlPoints.size(); ++i)
    if (!curve.controlPoints[i].allFinite())
      throw InputError(curveLabel(curve) + ": control point " + std::to_string(i) + " is not finite");
  if (curve.sampleCount < kMinSampleCount || curve.sampleCount > kMaxSampleCount)
    throw InputError(curveLabel(curve) + ": sample count " + std::to_string(curve.sampleCount) +
                     " is outside " + std::to_string(kMinSampleCount) + ".." + std::to_string(kMaxSampleCount));
}

void normalizeCurve(LibraryCurve& curve) {
  if (curve.controlPoints.empty()) return;
  Vector2d lo = curve.controlPoints.front(), hi = lo;
  for (const Vector2d& p : curve.controlPoints) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double size = (hi - lo).maxCoeff();
  if (!(size > 0)) return;
  const Vector2d centre = 0.5 * (lo + hi);
  for (Vector2d& p : curve.controlPoints) p = (p - centre) / size;
}

SplineShape::SplineShape(const LibraryCurve& curve) : closed_(curve.closed) {
  const auto& p = curve.controlPoints;
  const int m = static_cast<int>(p.size());
  if (!curve.isComplete())
    throw InputError(curveLabel(curve) + " needs at least " + std::to_string(curve.minimumControlPoints()) +
                     " control points (" + (curve.closed ? "closed" : "open") + "), has " + std::to_string(m));
  // Control point i of the extended sequence: wraps when closed, reflects past the ends when open.
  auto at = [&](int i) -> Vector2d {
    if (closed_) return p[static_cast<std::size_t>(((i % m) + m) % m)];
    if (i < 0) return 2.0 * p[0] - p[1];
    if (i >= m) return 2.0 * p[static_cast<std::size_t>(m - 1)] - p[static_cast<std::size_t>(m - 2)];
    return p[static_cast<std::size_t>(i)];
  };
  const int count = closed_ ? m : m - 1;
  segments_.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const Vector2d p0 = at(k - 1), p1 = at(k), p2 = at(k + 1), p3 = at(k + 2);
    Cubic s;
    if (curve.spline == SplineType::BSpline) {
      s.a = (p0 + 4.0 * p1 + p2) / 6.0;
      s.b = (p2 - p0) / 2.0;
      s.c = (p0 - 2.0 * p1 + p2) / 2.0;
      s.d = (-p0 + 3.0 * p1 - 3.0 * p2 + p3) / 6.0;
    } else {
      // Centripetal Catmull-Rom as a Hermite segment: the Barry-Goldman pyramid written with
      // its end tangents (Yuksel, Schaefer, Keyser 2011), scaled to u in [0, 1].
      const double d01 = centripetalStep(p0, p1), d12 = centripetalStep(p1, p2), d23 = centripetalStep(p2, p3);
      const Vector2d m1 = ((p1 - p0) / d01 - (p2 - p0) / (d01 + d12) + (p2 - p1) / d12) * d12;
      const Vector2d m2 = ((p2 - p1) / d12 - (p3 - p1) / (d12 + d23) + (p3 - p2) / d23) * d12;
      s.a = p1;
      s.b = m1;
      s.c = -3.0 * p1 + 3.0 * p2 - 2.0 * m1 - m2;
      s.d = 2.0 * p1 - 2.0 * p2 + m1 + m2;
    }
    segments_.push_back(s);
  }
}

void SplineShape::locate(double t, int& segment, double& u) const {
  const int n = segmentCount();
  t = std::clamp(t, 0.0, static_cast<double>(n));
  segment = std::min(static_cast<int>(std::floor(t)), n - 1);
  u = t - segment;
}

Eigen::Vector2d SplineShape::point(double t) const {
  int k;
  double u;
  locate(t, k, u);
  const Cubic& s = segments_[static_cast<std::size_t>(k)];
  return s.a + u * (s.b + u * (s.c + u * s.d));
}

Eigen::Vector2d SplineShape::tangent(double t) const {
  int k;
  double u;
  locate(t, k, u);
  const Cubic& s = segments_[static_cast<std::size_t>(k)];
  return s.b + u * (2.0 * s.c + 3.0 * u * s.d);
}

std::array<Eigen::Vector2d, 4> SplineShape::bezier(int segment) const {
  const Cubic& s = segments_.at(static_cast<std::size_t>(segment));
  return {s.a, s.a + s.b / 3.0, s.a + (2.0 * s.b + s.c) / 3.0, s.a + s.b + s.c + s.d};
}

}  // namespace cw::core
