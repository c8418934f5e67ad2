#include "core/analysis/rod_input.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cw::core {
namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

int edgeCount(const Polyline3& c) {
  const int n = static_cast<int>(c.points.size());
  return c.closed ? n : n - 1;
}

[[noreturn]] void fail(const std::ostringstream& s) { throw InputError(s.str()); }

void checkCurve(const Polyline3& c, int index) {
  const int n = static_cast<int>(c.points.size());
  std::ostringstream s;
  if (n < (c.closed ? 3 : 2)) {
    s << "curve " << index << " has " << n << " points; an " << (c.closed ? "closed" : "open")
      << " curve needs at least " << (c.closed ? 3 : 2);
    fail(s);
  }
  double extent = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!finite(c.points[i])) {
      s << "curve " << index << ", point " << i << " has a non-finite coordinate";
      fail(s);
    }
    extent = std::max(extent, (c.points[i] - c.points[0]).norm());
  }
  const int m = edgeCount(c);
  for (int e = 0; e < m; ++e) {
    const Eigen::Vector3d d = c.points[(e + 1) % n] - c.points[e];
    if (d.norm() <= 1e-12 * std::max(extent, 1e-300)) {
      s << "curve " << index << " has a zero-length edge between points " << e << " and " << (e + 1) % n
        << (c.closed && e == m - 1 ? " (a closed curve must not repeat its first point)" : "");
      fail(s);
    }
  }
  // A turn of (almost) 180 degrees has an infinite discrete curvature 2 tan(phi / 2).
  for (int i = c.closed ? 0 : 1; i < (c.closed ? n : n - 1); ++i) {
    const Eigen::Vector3d a = (c.points[i] - c.points[(i + n - 1) % n]).normalized();
    const Eigen::Vector3d b = (c.points[(i + 1) % n] - c.points[i]).normalized();
    if (1.0 + a.dot(b) < 1e-6) {
      s << "curve " << index << " turns back on itself at point " << i;
      fail(s);
    }
  }
  if (!c.normals.empty()) {
    if (static_cast<int>(c.normals.size()) != n) {
      s << "curve " << index << " has " << c.normals.size() << " normals for " << n << " points";
      fail(s);
    }
    for (int i = 0; i < n; ++i)
      if (!finite(c.normals[i]) || std::abs(c.normals[i].norm() - 1.0) > 1e-6) {
        s << "curve " << index << ", normal " << i << " is not a unit vector";
        fail(s);
      }
  }
}

}  // namespace

double RodNetworkInput::curveLength(int c) const {
  const Polyline3& p = curves.at(c);
  const int n = static_cast<int>(p.points.size());
  double len = 0.0;
  for (int e = 0; e < edgeCount(p); ++e) len += (p.points[(e + 1) % n] - p.points[e]).norm();
  return len;
}

Eigen::Vector3d RodNetworkInput::pointAt(int c, double t) const {
  const Polyline3& p = curves.at(c);
  const int n = static_cast<int>(p.points.size());
  const double len = curveLength(c);
  if (p.closed) {
    t = std::fmod(t, len);
    if (t < 0) t += len;
  } else {
    t = std::clamp(t, 0.0, len);
  }
  double s = 0.0;
  for (int e = 0; e < edgeCount(p); ++e) {
    const Eigen::Vector3d& a = p.points[e];
    const Eigen::Vector3d& b = p.points[(e + 1) % n];
    const double l = (b - a).norm();
    if (t <= s + l || e == edgeCount(p) - 1) return a + std::clamp((t - s) / l, 0.0, 1.0) * (b - a);
    s += l;
  }
  return p.points.back();
}

void validateRodInput(const RodNetworkInput& input) {
  std::ostringstream s;
  if (input.curves.empty()) throw InputError("the rod network has no curves");
  for (std::size_t c = 0; c < input.curves.size(); ++c) checkCurve(input.curves[c], static_cast<int>(c));
  const RodMaterial& m = input.material;
  if (!(std::isfinite(m.youngsModulus) && m.youngsModulus > 0)) {
    s << "Young's modulus must be positive (got " << m.youngsModulus << " MPa)";
    fail(s);
  }
  if (!(std::isfinite(m.poissonRatio) && m.poissonRatio > -1.0 && m.poissonRatio < 0.5)) {
    s << "Poisson ratio must lie in (-1, 0.5) (got " << m.poissonRatio << ")";
    fail(s);
  }
  if (!(std::isfinite(m.density) && m.density > 0)) {
    s << "density must be positive (got " << m.density << " t/mm^3)";
    fail(s);
  }
  if (!(std::isfinite(input.rodRadius) && input.rodRadius > 0)) {
    s << "rod radius must be positive (got " << input.rodRadius << " mm)";
    fail(s);
  }
  const int curveCount = static_cast<int>(input.curves.size());
  for (std::size_t j = 0; j < input.junctions.size(); ++j) {
    const Junction& jn = input.junctions[j];
    if (jn.members.empty()) {
      s << "junction " << j << " has no members";
      fail(s);
    }
    for (const RodSite& site : jn.members) {
      if (site.curve < 0 || site.curve >= curveCount) {
        s << "junction " << j << " refers to curve " << site.curve << ", but there are " << curveCount << " curves";
        fail(s);
      }
      const double len = input.curveLength(site.curve);
      const bool closed = input.curves[site.curve].closed;
      if (!std::isfinite(site.t) || site.t < 0.0 || site.t > len * (1.0 + 1e-12)) {
        s << "junction " << j << " sits at t = " << site.t << " on curve " << site.curve << ", outside [0, "
          << len << "]" << (closed ? " (closed curve)" : "");
        fail(s);
      }
    }
  }
}

}  // namespace cw::core
