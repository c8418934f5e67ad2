#include "core/sketch/sketch_edit.h"

#include "core/sketch/sketch_weave.h"
#include "core/util/input_error.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace cw::core {
namespace {

/** Each held step of the iron is this much weaker than the one before (section 4.1: the
 *  effect decreases while the curve is active). */
constexpr double kIronDecay = 0.93;
constexpr int kMaxDragRefinements = 4;
constexpr int kMinDragControlPoints = 10;

Sketch withCurve(const Sketch& sketch, int curve, SketchCurve shape, AdaptMode mode) {
  Sketch s = sketch;
  s.curves[static_cast<std::size_t>(curve)] = std::move(shape);
  return adaptSketch(std::move(s), {curve}, mode);
}

/** The parameter a control point's influence is centred at (its Greville abscissa). */
double centreOf(const SketchCurve& c, int i) {
  const auto [lo, hi] = supportOf(c.count(), c.closed, i);
  if (c.closed) return 0.5 * (lo + hi);
  const int m = c.spans();
  const auto knot = [m](int k) { return static_cast<double>(std::clamp(k - 3, 0, m)); };
  return (knot(i + 1) + knot(i + 2) + knot(i + 3)) / 3.0;
}

/** Distance between parameters (around the circle for a closed curve). */
double parameterGap(const SketchCurve& c, double a, double b) {
  if (!c.closed) return std::abs(a - b);
  const double d = std::fmod(std::abs(a - b), c.parameterEnd());
  return std::min(d, c.parameterEnd() - d);
}

/** One implicit fairing step of the free control points, the others held: minimises
 *  |P - P_old|^2 (in the curve's own metric) + lambda * integral |c''|^2. Implicit, so long
 *  waves flatten as readily as short wiggles (an explicit step would barely touch them). */
SketchCurve implicitFairing(const SketchCurve& c, const std::vector<bool>& free, double lambda) {
  const int n = c.count();
  std::vector<int> f, o;
  for (int i = 0; i < n; ++i) (free[static_cast<std::size_t>(i)] ? f : o).push_back(i);
  const Eigen::MatrixXd m = derivativeGram(n, c.closed, 0), k = derivativeGram(n, c.closed, 2);
  Eigen::MatrixXd a(f.size(), f.size()), rhs(f.size(), 3);
  for (std::size_t r = 0; r < f.size(); ++r) {
    rhs.row(static_cast<Eigen::Index>(r)).setZero();
    for (std::size_t q = 0; q < f.size(); ++q)
      a(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(q)) = m(f[r], f[q]) + lambda * k(f[r], f[q]);
    for (int q : f) rhs.row(static_cast<Eigen::Index>(r)) += m(f[r], q) * c.control[static_cast<std::size_t>(q)].transpose();
    for (int q : o) rhs.row(static_cast<Eigen::Index>(r)) -= lambda * k(f[r], q) * c.control[static_cast<std::size_t>(q)].transpose();
  }
  SketchCurve out = c;
  if (f.empty()) return out;
  const Eigen::MatrixXd x = a.ldlt().solve(rhs);
  for (std::size_t r = 0; r < f.size(); ++r)
    out.control[static_cast<std::size_t>(f[r])] = x.row(static_cast<Eigen::Index>(r)).transpose();
  return out;
}

void checkFinite(const Eigen::Vector3d& v, const char* what) {
  if (!v.allFinite()) throw InputError(std::string(what) + " has a non-finite coordinate");
}

}  // namespace

Sketch moveCurve(const Sketch& sketch, int curve, const Eigen::Vector3d& offset, AdaptMode mode) {
  checkCurveIndex(sketch, curve);
  checkFinite(offset, "the move");
  SketchCurve c = sketch.curves[static_cast<std::size_t>(curve)];
  for (Eigen::Vector3d& p : c.control) p += offset;
  return withCurve(sketch, curve, std::move(c), mode);
}

Sketch copyCurve(const Sketch& sketch, int curve, const Eigen::Vector3d& offset) {
  checkCurveIndex(sketch, curve);
  checkFinite(offset, "the copy's offset");
  Sketch s = sketch;
  SketchCurve c = sketch.curves[static_cast<std::size_t>(curve)];
  for (Eigen::Vector3d& p : c.control) p += offset;
  s.curves.push_back(std::move(c));
  return s;
}

Sketch mirrorCurve(const Sketch& sketch, int curve, const Plane& plane, bool copy, AdaptMode mode) {
  checkCurveIndex(sketch, curve);
  makePlane(plane.normal, plane.normal * plane.offset);  // refuses a degenerate plane
  SketchCurve m = mirroredCurve(sketch.curves[static_cast<std::size_t>(curve)], plane);
  if (!copy) return withCurve(sketch, curve, std::move(m), mode);
  Sketch s = sketch;
  s.curves.push_back(std::move(m));
  return s;
}

Sketch deleteCurve(const Sketch& sketch, int curve) {
  checkCurveIndex(sketch, curve);
  Sketch s;
  for (std::size_t i = 0; i < sketch.curves.size(); ++i)
    if (static_cast<int>(i) != curve) s.curves.push_back(sketch.curves[i]);
  for (SketchConnection c : sketch.connections) {
    if (c.a == curve || c.b == curve) continue;
    if (c.a > curve) --c.a;
    if (c.b > curve) --c.b;
    s.connections.push_back(c);
  }
  for (SketchLoop loop : sketch.patches) {  // a patch bounded by the curve goes with it
    if (std::any_of(loop.sides.begin(), loop.sides.end(), [&](const PieceRef& p) { return p.curve == curve; })) continue;
    for (PieceRef& p : loop.sides)
      if (p.curve > curve) --p.curve;
    s.patches.push_back(std::move(loop));
  }
  return s;
}

Sketch ironCurve(const Sketch& sketch, int curve, const IronStep& step, AdaptMode mode) {
  checkCurveIndex(sketch, curve);
  if (!std::isfinite(step.center) || !(step.halfWidth > 0) || !std::isfinite(step.halfWidth) ||
      !(std::abs(step.strength) <= kMaxIronStrength))
    throw InputError("the iron needs a finite centre, a positive width and a strength of at most " +
                     std::to_string(kMaxIronStrength));
  // An interval holding no control point's whole influence refines the curve (exactly) first.
  Sketch s = sketch;
  IronStep q = step;
  std::vector<bool> free;
  for (int attempt = 0;; ++attempt) {
    const SketchCurve& c = s.curves[static_cast<std::size_t>(curve)];
    free = controlPointsInside(c, q.center - q.halfWidth, q.center + q.halfWidth);
    if (!c.closed) free.front() = free.back() = false;  // the iron does not move a curve's ends
    if (std::count(free.begin(), free.end(), true) > 0 || attempt == kMaxDragRefinements) break;
    s = refineSketchCurve(std::move(s), curve);
    q.center *= 2;
    q.halfWidth *= 2;
  }
  if (std::count(free.begin(), free.end(), true) == 0)
    throw InputError("the iron's interval is too narrow for this curve: make it wider");
  const SketchCurve& c = s.curves[static_cast<std::size_t>(curve)];
  SketchCurve out = c;
  const SketchCurve smooth = implicitFairing(c, free, std::abs(q.strength) * std::pow(q.halfWidth / 2, 4));
  // Blend towards the faired curve (smoother) or away from it (sharpener), fading from the
  // pointer to the interval's ends.
  const double sign = q.strength > 0 ? 1.0 : -1.0;
  for (int i = 0; i < c.count(); ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    const double x = parameterGap(c, centreOf(c, i), q.center) / q.halfWidth;
    const double w = x < 1 ? (1 - x * x) * (1 - x * x) : 0.0;
    out.control[static_cast<std::size_t>(i)] +=
        sign * w * (smooth.control[static_cast<std::size_t>(i)] - c.control[static_cast<std::size_t>(i)]);
  }
  return withCurve(s, curve, std::move(out), mode);
}

double ironStrength(double initial, int step) { return initial * std::pow(kIronDecay, std::max(step, 0)); }

double ironHalfWidth(const SketchCurve& curve, double base, double distance, bool grow) {
  if (!grow || !(distance > 0)) return base;
  const double perSpan = arcLength(curve, 0, curve.parameterEnd()) / curve.spans();
  return perSpan > 0 ? base + distance / perSpan : base;
}

Sketch dragCurve(const Sketch& sketch, int curve, const DragRequest& r, AdaptMode mode) {
  checkCurveIndex(sketch, curve);
  checkFinite(r.target, "the drag target");
  const SketchCurve& c = sketch.curves[static_cast<std::size_t>(curve)];
  const double end = c.parameterEnd();
  const bool ordered = c.closed ? (r.t0 < r.grab && r.grab < r.t1 && r.t1 - r.t0 <= end)
                                : (0 <= r.t0 && r.t0 < r.grab && r.grab < r.t1 && r.t1 <= end);
  if (!std::isfinite(r.t0) || !std::isfinite(r.t1) || !ordered)
    throw InputError("the dragged point must lie between the two ends of the interval, on the curve");
  const auto order = r.influence == DragInfluence::Narrow ? DisplacementOrder::First : DisplacementOrder::Second;
  // A short interval holds too few control points: the curve is refined (exactly) until it has some.
  Sketch s = sketch;
  DragRequest q = r;
  for (int attempt = 0; attempt < kMaxDragRefinements; ++attempt) {
    const SketchCurve& shape = s.curves[static_cast<std::size_t>(curve)];
    std::vector<bool> free = controlPointsInside(shape, q.t0, q.t1);
    if (!shape.closed) free.front() = free.back() = false;
    // Too few free control points and the least change overshoots (a wave, not a bump).
    if (std::count(free.begin(), free.end(), true) >= kMinDragControlPoints || attempt + 1 == kMaxDragRefinements)
      if (auto moved = displaceCurve(shape, free, {{q.grab, q.target}}, order))
        return withCurve(s, curve, std::move(*moved), mode);
    s = refineSketchCurve(std::move(s), curve);
    q.t0 *= 2;
    q.t1 *= 2;
    q.grab *= 2;
  }
  throw InputError("the interval is too short to drag: choose its ends further apart");
}

}  // namespace cw::core
