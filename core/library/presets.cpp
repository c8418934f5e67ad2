#include "core/library/presets.h"

#include "core/util/input_error.h"

#include <Eigen/Dense>
#include <cmath>
#include <functional>

namespace cw::core {
namespace {

using Eigen::Vector2d;
using Curve2 = std::function<Vector2d(double)>;

/** Control points along a parametric shape for a Catmull-Rom curve through them: a new point
 *  whenever the shape has turned by `maxTurn` or run `maxStep` (relative to its size) since the
 *  last one, so tight loops get more points than gentle arcs. */
std::vector<Vector2d> pointsAlong(const Curve2& f, double t0, double t1, bool closed, double maxTurn = 0.6,
                                  double maxStep = 0.2) {
  constexpr int kDense = 4000;
  std::vector<Vector2d> dense;
  for (int i = 0; i <= kDense; ++i) dense.push_back(f(t0 + (t1 - t0) * i / kDense));
  Vector2d lo = dense.front(), hi = lo;
  for (const Vector2d& p : dense) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double size = (hi - lo).maxCoeff();
  std::vector<Vector2d> out{dense.front()};
  double turned = 0, run = 0;
  for (int i = 1; i < kDense; ++i) {
    const Vector2d in = dense[static_cast<std::size_t>(i)] - dense[static_cast<std::size_t>(i - 1)];
    const Vector2d next = dense[static_cast<std::size_t>(i + 1)] - dense[static_cast<std::size_t>(i)];
    turned += std::abs(std::atan2(in.x() * next.y() - in.y() * next.x(), in.dot(next)));
    run += in.norm();
    // A tight tip turns a lot in no distance: a minimum run keeps points there apart.
    if ((turned >= maxTurn && run >= 0.2 * maxStep * size) || run >= maxStep * size) {
      out.push_back(dense[static_cast<std::size_t>(i)]);
      turned = run = 0;
    }
  }
  // An open shape ends on its last point; a closed one returns to its first, which is not repeated.
  if (!closed) {
    if ((out.back() - dense.back()).norm() < 0.3 * maxStep * size) out.pop_back();
    out.push_back(dense.back());
  } else if ((out.back() - dense.front()).norm() < 0.3 * maxStep * size) {
    out.pop_back();
  }
  return out;
}

LibraryCurve finish(const std::string& name, bool closed, SplineType type, std::vector<Vector2d> pts) {
  LibraryCurve c;
  c.name = name;
  c.closed = closed;
  c.spline = type;
  c.controlPoints = std::move(pts);
  normalizeCurve(c);
  return c;
}

/** Control points of a uniform cubic B-spline whose joints are the points q (C2 through them):
 *  (p[k-1] + 4 p[k] + p[k+1]) / 6 = q[k], cyclic when closed, end points fixed when open. */
std::vector<Vector2d> interpolatingBSpline(const std::vector<Vector2d>& q, bool closed) {
  const int m = static_cast<int>(q.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd rhs(m, 2);
  for (int k = 0; k < m; ++k) {
    rhs.row(k) = q[static_cast<std::size_t>(k)].transpose();
    if (!closed && (k == 0 || k == m - 1)) {
      A(k, k) = 1;
      continue;
    }
    A(k, (k + m - 1) % m) += 1.0 / 6;
    A(k, k) += 4.0 / 6;
    A(k, (k + 1) % m) += 1.0 / 6;
  }
  const Eigen::MatrixXd p = A.partialPivLu().solve(rhs);
  std::vector<Vector2d> out;
  for (int k = 0; k < m; ++k) out.emplace_back(p(k, 0), p(k, 1));
  return out;
}

/** A clothoid piece from s0 to s1 as a C2 B-spline through points equally spaced in arc
 *  length, so its curvature stays close to the clothoid's linear one. */
std::vector<Vector2d> clothoid(double s0, double s1, int points);

/** A closed B-spline over a regular polygon of m points, stretched by (sx, sy). */
LibraryCurve ring(const std::string& name, int m, double sx, double sy) {
  std::vector<Vector2d> pts;
  for (int i = 0; i < m; ++i) {
    const double a = 2 * M_PI * i / m;
    pts.emplace_back(sx * std::cos(a), sy * std::sin(a));
  }
  return finish(name, true, SplineType::BSpline, std::move(pts));
}

/** The clothoid (Euler spiral) x = C(s), y = S(s), curvature pi s: Fresnel integrals by
 *  Simpson's rule from 0. */
Vector2d fresnel(double s) {
  constexpr int kSteps = 400;
  const double h = s / kSteps;
  Vector2d sum(0, 0);
  for (int i = 0; i <= kSteps; ++i) {
    const double u = i * h, w = (i == 0 || i == kSteps) ? 1 : (i % 2 ? 4 : 2);
    sum += w * Vector2d(std::cos(M_PI * u * u / 2), std::sin(M_PI * u * u / 2));
  }
  return sum * h / 3;
}

std::vector<Vector2d> clothoid(double s0, double s1, int points) {
  std::vector<Vector2d> q;
  for (int i = 0; i < points; ++i) q.push_back(fresnel(s0 + (s1 - s0) * i / (points - 1)));
  return interpolatingBSpline(q, false);
}

/** Leaf outline with alternating teeth: x from the tip (0.5) round to the stalk (-0.5) and back. */
std::vector<Vector2d> zigZagLeaf() {
  constexpr int kTeeth = 7;  // per side
  auto width = [](double x) { return 0.3 * std::pow(std::sin(M_PI * (0.5 - x)), 0.8); };
  std::vector<Vector2d> pts{{0.5, 0.0}};
  for (int side : {1, -1}) {
    for (int k = 1; k < 2 * kTeeth; ++k) {
      const double x = side > 0 ? 0.5 - static_cast<double>(k) / (2 * kTeeth) : -0.5 + static_cast<double>(k) / (2 * kTeeth);
      const double w = width(x) * (k % 2 ? 1.12 : 0.86);
      pts.emplace_back(x, side * w);
    }
    if (side > 0) pts.emplace_back(-0.5, 0.0);
  }
  return pts;
}

}  // namespace

const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names{"Circle", "Ellipse", "Euler spiral", "S-scroll", "Teardrop",
                                              "Heart",  "Milk bottle", "Rose", "Wave", "Zig-zag leaf"};
  return names;
}

LibraryCurve makePreset(const std::string& name) {
  const SplineType cr = SplineType::CatmullRom;
  if (name == "Circle") return ring(name, 12, 1.0, 1.0);
  if (name == "Ellipse") return ring(name, 12, 1.0, 0.6);
  const SplineType bs = SplineType::BSpline;
  if (name == "Euler spiral") return finish(name, false, bs, clothoid(0.0, 2.4, 25));
  if (name == "S-scroll") return finish(name, false, bs, clothoid(-2.2, 2.2, 37));
  if (name == "Teardrop")
    return finish(name, true, cr, pointsAlong([](double t) {
      return Vector2d(std::sin(t) * std::sin(t / 2), std::cos(t));
    }, 0.0, 2 * M_PI, true));
  if (name == "Heart")
    return finish(name, true, cr, pointsAlong([](double t) {
      const double s = std::sin(t);
      return Vector2d(16 * s * s * s, 13 * std::cos(t) - 5 * std::cos(2 * t) - 2 * std::cos(3 * t) - std::cos(4 * t));
    }, 0.0, 2 * M_PI, true));
  if (name == "Milk bottle") {
    // Upright bottle: flat base, round body, shoulders, neck and a lip, drawn counter-clockwise.
    const std::vector<Vector2d> half{{0.0, -0.5}, {0.24, -0.49}, {0.31, -0.42}, {0.33, -0.1}, {0.31, 0.05},
                                     {0.21, 0.17}, {0.13, 0.27}, {0.115, 0.39}, {0.14, 0.45}, {0.12, 0.5}};
    std::vector<Vector2d> pts(half.begin(), half.end());
    for (auto it = half.rbegin(); it != half.rend() - 1; ++it)
      if (it->x() != 0.0) pts.emplace_back(-it->x(), it->y());
    return finish(name, true, cr, std::move(pts));
  }
  if (name == "Rose") {
    // A hypotrochoid with five loops: self-intersecting on purpose. Its loops need more
    // samples than the default to be resolved.
    LibraryCurve c = finish(name, true, cr, pointsAlong([](double t) {
      return Vector2d(std::cos(t) + 0.42 * std::cos(4 * t), std::sin(t) - 0.42 * std::sin(4 * t));
    }, 0.0, 2 * M_PI, true));
    c.sampleCount = 100;
    return c;
  }
  if (name == "Wave") {
    std::vector<Vector2d> pts;
    for (int k = 0; k <= 8; ++k) pts.emplace_back(k / 8.0, 0.22 * std::sin(M_PI * k / 2));  // peaks and zeros
    return finish(name, false, cr, std::move(pts));
  }
  if (name == "Zig-zag leaf") return finish(name, true, cr, zigZagLeaf());
  std::string known;
  for (const auto& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown preset '" + name + "' (known: " + known + ")");
}

std::vector<LibraryCurve> allPresets() {
  std::vector<LibraryCurve> out;
  for (const auto& n : presetNames()) out.push_back(makePreset(n));
  return out;
}

}  // namespace cw::core
