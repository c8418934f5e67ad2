#include "core/sketch/sketch_stroke.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cw::core {
namespace {

/** Points closer than this share of the stroke's extent are repeats. */
constexpr double kRepeatFraction = 1e-9;
/** A stroke closes only when it is this many times longer than the closing distance. */
constexpr double kMinLoopLengthFactor = 6.0;
/** Corners: the turn between the directions a window before and after a point, the window
 *  a share of the stroke's length (long enough that jitter does not count). */
constexpr double kCornerWindow = 0.03;
constexpr double kCornerAngle = 70.0 * std::numbers::pi / 180.0;
/** Weight of the fairness term, in the curve's arc-normalised parameter (see fairnessFor). */
constexpr double kStrokeFairness = 1e-7;
/** Each fitting round multiplies the spans by this until the tolerance holds. */
constexpr double kSpanGrowth = 1.4;
constexpr int kPointsPerSpan = 3;
/** A fit may stay this many times the pointer's noise away from the stroke's points. */
constexpr double kNoiseTolerance = 2.0;
/** The jitter filter's half window, a share of the stroke's length. */
constexpr double kJitterWindow = 0.01;
/** Rounds of parameter correction after the first fit, and Newton steps in each. */
constexpr int kParameterCorrections = 3;
constexpr int kParameterNewtonSteps = 3;

double extent(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d lo = pts.front(), hi = pts.front();
  for (const Eigen::Vector3d& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

/** The point at arc fraction u (on the loop when closed). */
Eigen::Vector3d atFraction(const PreparedStroke& s, double u) {
  const std::size_t n = s.points.size();
  if (s.closed) u -= std::floor(u);
  else u = std::clamp(u, 0.0, 1.0);
  auto it = std::upper_bound(s.u.begin(), s.u.end(), u);
  const std::size_t i = it == s.u.begin() ? 0 : static_cast<std::size_t>(it - s.u.begin()) - 1;
  const std::size_t j = i + 1 < n ? i + 1 : (s.closed ? 0 : i);
  const double uj = i + 1 < n ? s.u[j] : 1.0;
  const double w = uj > s.u[i] ? (u - s.u[i]) / (uj - s.u[i]) : 0.0;
  return (1 - w) * s.points[i] + w * s.points[j];
}

std::vector<double> findCorners(const PreparedStroke& s) {
  std::vector<double> turn(s.points.size(), 0.0);
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const double u = s.u[k];
    if (!s.closed && (u < kCornerWindow || u > 1 - kCornerWindow)) continue;
    const Eigen::Vector3d a = s.points[k] - atFraction(s, u - kCornerWindow);
    const Eigen::Vector3d b = atFraction(s, u + kCornerWindow) - s.points[k];
    if (a.norm() == 0 || b.norm() == 0) continue;
    turn[k] = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
  }
  std::vector<double> corners;
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    if (turn[k] < kCornerAngle) continue;
    bool peak = true;  // the sharpest point within a window
    for (std::size_t j = 0; j < s.points.size() && peak; ++j) {
      double du = std::abs(s.u[j] - s.u[k]);
      if (s.closed) du = std::min(du, 1 - du);
      if (j != k && du < kCornerWindow && (turn[j] > turn[k] || (turn[j] == turn[k] && j < k))) peak = false;
    }
    if (peak && (corners.empty() || s.u[k] - corners.back() > 2 * kCornerWindow)) corners.push_back(s.u[k]);
  }
  return corners;
}

struct Attempt {
  StrokeFit fit;
  bool ok = false;
};

/** Each point averaged with its neighbours within a window (not across a corner or an end):
 *  the pointer's jitter, which no tolerance should make the fit follow. */
std::vector<Eigen::Vector3d> smoothedPoints(const PreparedStroke& s) {
  const std::size_t n = s.points.size();
  std::vector<Eigen::Vector3d> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    // A symmetric window, narrowed near an end so the average does not pull the end inward.
    const double half = s.closed ? kJitterWindow : std::min({kJitterWindow, s.u[k], 1 - s.u[k]});
    Eigen::Vector3d sum = s.points[k];
    double count = 1;
    for (int dir : {-1, 1})
      for (std::size_t step = 1; step < n; ++step) {
        const std::ptrdiff_t j0 = static_cast<std::ptrdiff_t>(k) + dir * static_cast<std::ptrdiff_t>(step);
        if (!s.closed && (j0 < 0 || j0 >= static_cast<std::ptrdiff_t>(n))) break;
        const auto j = static_cast<std::size_t>((j0 % static_cast<std::ptrdiff_t>(n) + static_cast<std::ptrdiff_t>(n)) %
                                                static_cast<std::ptrdiff_t>(n));
        double du = s.u[j] - s.u[k];
        if (s.closed) du -= std::round(du);
        if (std::abs(du) > half) break;
        sum += s.points[j];
        count += 1;
      }
    out[k] = sum / count;
  }
  return out;
}

/** Moves each point's parameter to its nearest curve point, so the fit measures distances
 *  across the curve, not along it. */
void correctParameters(const SketchCurve& c, const std::vector<Eigen::Vector3d>& pts, std::vector<double>& params) {
  const double end = c.parameterEnd();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    double t = params[k];
    if (!c.closed && (k == 0 || k + 1 == pts.size())) continue;  // the ends stay at the curve's ends
    for (int it = 0; it < kParameterNewtonSteps; ++it) {
      const Eigen::Vector3d r = c.point(t) - pts[k], d1 = c.derivative(t, 1), d2 = c.derivative(t, 2);
      const double h = d1.squaredNorm() + r.dot(d2);
      if (!(h > 0)) break;
      t = std::clamp(t - r.dot(d1) / h, params[k] - 0.5, params[k] + 0.5);
      if (!c.closed) t = std::clamp(t, 0.0, end);
    }
    params[k] = t;
  }
}

Attempt fitAt(const PreparedStroke& s, const std::vector<Eigen::Vector3d>& data,
              const std::vector<StrokeConstraint>& constraints, int spans) {
  CurveFitProblem p;
  p.closed = s.closed;
  p.count = s.closed ? spans : spans + 3;
  // Arc-normalised fairness: integral |d2c/ds2|^2 ds = spans^3 integral |c''(t)|^2 dt, s = t / spans.
  p.fairness = kStrokeFairness * std::pow(spans, 3);
  const std::size_t n = s.points.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double prev = k > 0 ? s.u[k] - s.u[k - 1] : (s.closed ? s.u[0] + 1 - s.u[n - 1] : 0.0);
    const double next = k + 1 < n ? s.u[k + 1] - s.u[k] : (s.closed ? 1 - s.u[k] : 0.0);
    p.params.push_back(s.u[k] * spans);
    p.points.push_back(data[k]);
    p.weights.push_back(0.5 * (prev + next));
  }
  Attempt a;
  for (const StrokeConstraint& c : constraints) {
    const double t = std::min(c.u * spans, s.closed ? std::nextafter(spans, 0.0) : spans);
    p.constraints.push_back({t, c.point});
    a.fit.constraintParams.push_back(t);
  }
  if (!s.closed) {  // an open curve starts and ends where the stroke does, unless held elsewhere there
    const auto held = [&](double u) {
      return std::any_of(constraints.begin(), constraints.end(), [&](const StrokeConstraint& c) { return std::abs(c.u - u) < 1e-9; });
    };
    if (!held(0)) p.constraints.push_back({0.0, s.points.front()});
    if (!held(1)) p.constraints.push_back({static_cast<double>(spans), s.points.back()});
  }
  for (int round = 0; round <= kParameterCorrections; ++round) {
    auto curve = solveCurveFit(p);
    if (!curve) return {};
    a.fit.curve = std::move(*curve);
    if (round < kParameterCorrections) correctParameters(a.fit.curve, data, p.params);
  }
  a.fit.pointParams = p.params;
  for (std::size_t k = 0; k < n; ++k)
    a.fit.deviation = std::max(a.fit.deviation, (a.fit.curve.point(p.params[k]) - data[k]).norm());
  a.ok = true;
  return a;
}

}  // namespace

PreparedStroke prepareStroke(const std::vector<Eigen::Vector3d>& input, double closeDistance) {
  for (std::size_t i = 0; i < input.size(); ++i)
    if (!input[i].allFinite()) throw InputError("stroke point " + std::to_string(i) + " has a non-finite coordinate");
  if (input.size() < 2) throw InputError("a stroke needs at least two distinct points");
  const double repeat = kRepeatFraction * std::max(extent(input), 1e-300);
  std::vector<Eigen::Vector3d> pts;
  for (const Eigen::Vector3d& p : input)
    if (pts.empty() || (p - pts.back()).norm() > repeat) pts.push_back(p);
  if (pts.size() < 2) throw InputError("a stroke needs at least two distinct points");
  double open = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) open += (pts[i] - pts[i - 1]).norm();
  const double gap = (pts.back() - pts.front()).norm();
  const bool closed = pts.size() >= 4 && gap <= closeDistance && open > kMinLoopLengthFactor * closeDistance;
  if (closed && gap <= repeat) pts.pop_back();
  return preparedAs(std::move(pts), closed);
}

PreparedStroke preparedAs(std::vector<Eigen::Vector3d> points, bool closed) {
  PreparedStroke s;
  s.points = std::move(points);
  s.closed = closed;
  std::vector<double> run{0.0};
  for (std::size_t i = 1; i < s.points.size(); ++i) run.push_back(run.back() + (s.points[i] - s.points[i - 1]).norm());
  s.length = run.back() + (closed ? (s.points.back() - s.points.front()).norm() : 0.0);
  if (!(s.length > 0)) throw InputError("a stroke needs at least two distinct points");
  for (double r : run) s.u.push_back(r / s.length);
  s.corners = findCorners(s);
  return s;
}

std::vector<PreparedStroke> splitAtCorners(const PreparedStroke& s) {
  if (s.corners.empty()) return {s};
  const std::size_t n = s.points.size();
  std::vector<std::size_t> at;  // the point index of each corner
  for (double c : s.corners)
    at.push_back(static_cast<std::size_t>(std::lower_bound(s.u.begin(), s.u.end(), c - 1e-15) - s.u.begin()));
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  if (!s.closed) {
    std::size_t from = 0;
    for (std::size_t c : at) {
      pieces.emplace_back(s.points.begin() + static_cast<std::ptrdiff_t>(from), s.points.begin() + static_cast<std::ptrdiff_t>(c) + 1);
      from = c;
    }
    pieces.emplace_back(s.points.begin() + static_cast<std::ptrdiff_t>(from), s.points.end());
  } else {
    for (std::size_t i = 0; i < at.size(); ++i) {
      std::vector<Eigen::Vector3d> piece;
      const std::size_t end = at[(i + 1) % at.size()];
      for (std::size_t k = at[i];; k = (k + 1) % n) {
        piece.push_back(s.points[k]);
        if (k == end && piece.size() > 1) break;
      }
      pieces.push_back(std::move(piece));
    }
  }
  std::vector<PreparedStroke> out;
  for (auto& piece : pieces) {
    if (piece.size() < 2) continue;
    PreparedStroke p = preparedAs(std::move(piece), false);
    p.corners.clear();  // each piece runs from corner to corner
    out.push_back(std::move(p));
  }
  return out;
}

StrokeFit fitStroke(const PreparedStroke& s, const std::vector<StrokeConstraint>& constraints, double tolerance,
                    double pointerNoise) {
  const double allowed = std::max(tolerance * s.length, kNoiseTolerance * pointerNoise);
  // The fewest spans that keep the shape (without the constraints, which may pull away from
  // the stroke by design), then the constrained fit at that count.
  const int least = s.closed ? 4 : 1;
  int spans = least;
  const std::vector<Eigen::Vector3d> data = smoothedPoints(s);
  // No more spans than a few stroke points each can support: beyond that the fit follows noise.
  const int most = std::clamp(static_cast<int>(s.points.size()) / kPointsPerSpan, least, kMaxStrokeSpans);
  for (;;) {
    const Attempt a = fitAt(s, data, {}, spans);
    if ((a.ok && a.fit.deviation <= allowed) || spans >= most) break;
    spans = std::min(most, std::max(spans + 1, static_cast<int>(std::ceil(spans * kSpanGrowth))));
  }
  if (!constraints.empty()) spans = std::max(spans, static_cast<int>(constraints.size()) + (s.closed ? 3 : 1));
  for (int tries = 0; tries < 4; ++tries, spans = std::min(2 * spans, 4 * kMaxStrokeSpans)) {
    Attempt a = fitAt(s, data, constraints, spans);
    if (a.ok) return std::move(a.fit);
  }
  throw InputError("the stroke cannot pass through all " + std::to_string(constraints.size()) +
                   " points where it meets the sketch: they lie too close together along it");
}

}  // namespace cw::core
