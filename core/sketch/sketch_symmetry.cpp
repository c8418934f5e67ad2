// Symmetric drawing and mirrors (seed paper 001_*, section 3.1): the designer draws the whole
// stroke; it is made symmetric by averaging its two halves, not by mirroring one of them.
#include "core/sketch/sketch_weave.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>

namespace cw::core {
namespace {

struct PlaneCrossing {
  std::size_t segment = 0;  ///< between points segment and segment + 1 (mod n)
  double fraction = 0;
  double u = 0;
  Eigen::Vector3d point{0, 0, 0};
};

std::vector<PlaneCrossing> planeCrossings(const PreparedStroke& s, const Plane& plane) {
  std::vector<PlaneCrossing> out;
  const std::size_t n = s.points.size();
  const std::size_t segments = s.closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const std::size_t j = (i + 1) % n;
    const double a = plane.signedDistance(s.points[i]), b = plane.signedDistance(s.points[j]);
    if ((a < 0) == (b < 0)) continue;
    const double f = a / (a - b);
    const double uj = j == 0 ? 1.0 : s.u[j];
    out.push_back({i, f, s.u[i] + f * (uj - s.u[i]), s.points[i] + f * (s.points[j] - s.points[i])});
  }
  return out;
}

/** The points from crossing `from` to crossing `to` going forward (around a closed stroke). */
std::vector<Eigen::Vector3d> between(const PreparedStroke& s, const PlaneCrossing& from, const PlaneCrossing& to) {
  const std::size_t n = s.points.size();
  std::vector<Eigen::Vector3d> out{from.point};
  for (std::size_t i = (from.segment + 1) % n;; i = (i + 1) % n) {
    out.push_back(s.points[i]);
    if (i == to.segment) break;
  }
  out.push_back(to.point);
  return out;
}

std::vector<Eigen::Vector3d> head(const PreparedStroke& s, const PlaneCrossing& x) {
  std::vector<Eigen::Vector3d> out(s.points.begin(), s.points.begin() + static_cast<std::ptrdiff_t>(x.segment) + 1);
  out.push_back(x.point);
  return out;
}

std::vector<Eigen::Vector3d> tail(const PreparedStroke& s, const PlaneCrossing& x) {
  std::vector<Eigen::Vector3d> out{x.point};
  out.insert(out.end(), s.points.begin() + static_cast<std::ptrdiff_t>(x.segment) + 1, s.points.end());
  return out;
}

/** (a_k + R b_k) / 2 for two resampled halves. */
std::vector<Eigen::Vector3d> averaged(std::vector<Eigen::Vector3d> a, std::vector<Eigen::Vector3d> b, int count,
                                      const Plane& plane) {
  a = resampleByArc(a, false, count);
  b = resampleByArc(b, false, count);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = 0.5 * (a[k] + plane.reflect(b[k]));
  return a;
}

const PlaneCrossing& nearestTo(const std::vector<PlaneCrossing>& xs, double u, bool around) {
  const auto gap = [&](const PlaneCrossing& x) {
    const double d = std::abs(x.u - u);
    return around ? std::min(d, 1 - d) : d;
  };
  return *std::min_element(xs.begin(), xs.end(), [&](const auto& a, const auto& b) { return gap(a) < gap(b); });
}

}  // namespace

std::vector<Eigen::Vector3d> resampleByArc(const std::vector<Eigen::Vector3d>& pts, bool closed, int count) {
  const std::size_t n = pts.size();
  std::vector<double> run{0.0};
  for (std::size_t i = 1; i < n; ++i) run.push_back(run.back() + (pts[i] - pts[i - 1]).norm());
  const double total = run.back() + (closed ? (pts.front() - pts.back()).norm() : 0.0);
  std::vector<Eigen::Vector3d> out;
  std::size_t seg = 0;
  for (int k = 0; k < count; ++k) {
    const double at = total * k / (closed ? count : std::max(count - 1, 1));
    while (seg + 1 < n && run[seg + 1] < at) ++seg;
    const Eigen::Vector3d& a = pts[seg];
    const Eigen::Vector3d& b = seg + 1 < n ? pts[seg + 1] : pts.front();
    const double len = (seg + 1 < n ? run[seg + 1] : total) - run[seg];
    const double f = len > 0 ? std::clamp((at - run[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back(a + f * (b - a));
  }
  if (!closed && count > 1) out.back() = pts.back();
  return out;
}

PreparedStroke symmetricStroke(const PreparedStroke& s, const Plane& plane) {
  const std::vector<PlaneCrossing> xs = planeCrossings(s, plane);
  if (xs.empty() || (s.closed && xs.size() < 2))
    throw InputError("the stroke does not cross the plane of symmetry");
  const int half = std::max<int>(static_cast<int>(s.points.size()) / 2 + 1, 8);
  if (!s.closed) {
    const PlaneCrossing& x = nearestTo(xs, 0.5, false);
    std::vector<Eigen::Vector3d> before = head(s, x);
    std::reverse(before.begin(), before.end());
    const std::vector<Eigen::Vector3d> h = averaged(tail(s, x), before, half, plane);
    std::vector<Eigen::Vector3d> pts;
    for (std::size_t k = h.size() - 1; k >= 1; --k) pts.push_back(plane.reflect(h[k]));
    pts.insert(pts.end(), h.begin(), h.end());
    return preparedAs(std::move(pts), false);
  }
  const PlaneCrossing& x1 = xs.front();
  const PlaneCrossing& x2 = nearestTo(xs, x1.u + 0.5 - std::floor(x1.u + 0.5), true);
  if (&x1 == &x2) throw InputError("the closed stroke must cross the plane of symmetry twice");
  std::vector<Eigen::Vector3d> back = between(s, x2, x1);
  std::reverse(back.begin(), back.end());
  const std::vector<Eigen::Vector3d> h = averaged(between(s, x1, x2), back, half, plane);
  std::vector<Eigen::Vector3d> pts(h.begin(), h.end());
  for (std::size_t k = h.size() - 2; k >= 1; --k) pts.push_back(plane.reflect(h[k]));
  return preparedAs(std::move(pts), true);
}

SketchCurve symmetrizedCurve(const SketchCurve& c, const Plane& plane) {
  // Reversing the parameter maps control point i to n - 1 - i (open, clamped knots are
  // symmetric) or to 2 - i mod n (closed, when t = 0 lies on the plane).
  SketchCurve out = c;
  const int n = c.count();
  for (int i = 0; i < n; ++i) {
    const int j = c.closed ? ((2 - i) % n + n) % n : n - 1 - i;
    out.control[static_cast<std::size_t>(i)] = 0.5 * (c.control[static_cast<std::size_t>(i)] +
                                                      plane.reflect(c.control[static_cast<std::size_t>(j)]));
  }
  return out;
}

SketchCurve mirroredCurve(const SketchCurve& c, const Plane& plane) {
  SketchCurve out = c;
  for (Eigen::Vector3d& p : out.control) p = plane.reflect(p);
  return out;
}

}  // namespace cw::core
