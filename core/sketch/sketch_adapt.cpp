// Adapting the network to a changed curve (seed paper 001_*, section 3.3).
#include "core/sketch/sketch_edit.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>

namespace cw::core {
namespace {

/** A curve too coarse to move one connection without moving its neighbours is refined (its
 *  spans doubled, exactly) at most this many times. */
constexpr int kMaxAdaptRefinements = 4;
/** Parameters this close are the same place on a curve (a junction of several curves). */
constexpr double kSameParameter = 1e-9;

struct Target {
  std::size_t connection;  ///< index into sketch.connections
  bool sideA;              ///< the adapted curve is the connection's side a
};

int partnerOf(const SketchConnection& c, bool sideA) { return sideA ? c.b : c.a; }

void refine(Sketch& s, int curve) {
  if (2 * s.curves[static_cast<std::size_t>(curve)].count() + 3 > kMaxControlPoints)
    throw InputError("curve " + std::to_string(curve) + " would need more than " + std::to_string(kMaxControlPoints) +
                     " control points for this edit");
  s.curves[static_cast<std::size_t>(curve)] = refinedCurve(s.curves[static_cast<std::size_t>(curve)]);
  for (SketchConnection& c : s.connections) {
    if (c.a == curve) c.ta *= 2;
    if (c.b == curve) c.tb *= 2;
  }
  for (SketchLoop& loop : s.patches)
    for (PieceRef& p : loop.sides)
      if (p.curve == curve) {
        p.t0 *= 2;
        p.t1 *= 2;
      }
}

std::vector<PointConstraint> targetPoints(const Sketch& s, const std::vector<Target>& targets) {
  std::vector<PointConstraint> out;
  for (const Target& t : targets) {
    const SketchConnection& c = s.connections[t.connection];
    const int partner = partnerOf(c, t.sideA);
    const double tp = t.sideA ? c.tb : c.ta;
    out.push_back({t.sideA ? c.ta : c.tb, s.curves[static_cast<std::size_t>(partner)].point(tp)});
  }
  return out;
}

/** Local mode: only the pieces between the fixed connection points (and ends) around the
 *  moving ones may change. */
std::vector<bool> localFreedom(const Sketch& s, int d, const std::vector<PointConstraint>& moving) {
  const SketchCurve& curve = s.curves[static_cast<std::size_t>(d)];
  const double end = curve.parameterEnd();
  const auto isMoving = [&](double t) {
    return std::any_of(moving.begin(), moving.end(),
                       [&](const PointConstraint& m) { return std::abs(m.t - t) < kSameParameter; });
  };
  std::vector<double> fixed;
  for (double t : s.connectionParameters(d))
    if (!isMoving(t)) fixed.push_back(t);
  std::vector<bool> free(static_cast<std::size_t>(curve.count()), false);
  const auto addInterval = [&](double a, double b) {
    const std::vector<bool> inside = controlPointsInside(curve, a, b);
    for (std::size_t i = 0; i < free.size(); ++i) free[i] = free[i] || inside[i];
  };
  for (const PointConstraint& m : moving) {
    double lo = curve.closed ? m.t - end : 0.0, hi = curve.closed ? m.t + end : end;
    for (double f : fixed) {
      // On a circle, a fixed point before m also lies one period after it.
      for (double g : curve.closed ? std::vector<double>{f - end, f, f + end} : std::vector<double>{f}) {
        if (g < m.t) lo = std::max(lo, g);
        if (g > m.t) hi = std::min(hi, g);
      }
    }
    addInterval(lo, hi);
  }
  if (!curve.closed) {  // free ends stay put unless a moving connection sits on them
    if (!isMoving(0.0)) free.front() = false;
    if (!isMoving(end)) free.back() = false;
  }
  return free;
}

/** Moves curve d so its targets hold, refining it when it is too coarse; throws when it
 *  cannot. `global`: the whole curve may move, its free ends held. */
void adaptCurve(Sketch& s, int d, const std::vector<Target>& targets, bool global) {
  for (int attempt = 0; attempt <= kMaxAdaptRefinements; ++attempt) {
    const SketchCurve& curve = s.curves[static_cast<std::size_t>(d)];
    std::vector<PointConstraint> points = targetPoints(s, targets);
    std::vector<bool> free;
    if (global) {
      free.assign(static_cast<std::size_t>(curve.count()), true);
      if (!curve.closed) {
        const std::vector<double> params = s.connectionParameters(d);
        for (double t : {0.0, curve.parameterEnd()}) {
          const bool taken = std::any_of(points.begin(), points.end(),
                                         [&](const PointConstraint& p) { return std::abs(p.t - t) < kSameParameter; });
          if (!taken) points.push_back({t, curve.point(t)});
        }
      }
    } else {
      free = localFreedom(s, d, points);
    }
    if (auto moved = displaceCurve(curve, free, points)) {
      s.curves[static_cast<std::size_t>(d)] = std::move(*moved);
      return;
    }
    refine(s, d);
  }
  throw InputError("curve " + std::to_string(d) +
                   " cannot follow the change to the curves it crosses without moving its other connection points");
}

std::vector<Target> targetsOf(const Sketch& s, int d, const std::set<int>& fixedCurves) {
  std::vector<Target> out;
  for (std::size_t i = 0; i < s.connections.size(); ++i) {
    const SketchConnection& c = s.connections[i];
    if (c.a == d && c.b != d && fixedCurves.count(c.b)) out.push_back({i, true});
    if (c.b == d && c.a != d && fixedCurves.count(c.a)) out.push_back({i, false});
  }
  return out;
}

void checkConnections(const Sketch& s) {
  const double tolerance = kConnectionTolerance * s.size();
  for (std::size_t i = 0; i < s.connections.size(); ++i)
    if (s.connectionGap(s.connections[i]) > tolerance)
      throw InputError("the curves " + std::to_string(s.connections[i].a) + " and " +
                       std::to_string(s.connections[i].b) + " could not be kept connected");
}

}  // namespace

Sketch adaptSketch(Sketch s, const std::vector<int>& changed, AdaptMode mode, std::vector<int>* adapted) {
  for (int c : changed) checkCurveIndex(s, c);
  const double tolerance = 0.01 * kConnectionTolerance * s.size();
  std::set<int> done(changed.begin(), changed.end());
  std::set<int> moved;
  std::deque<int> queue;
  const auto enqueuePartners = [&](int c) {
    for (const SketchConnection& k : s.connections) {
      if (s.connectionGap(k) <= tolerance) continue;
      if (k.a == c && !done.count(k.b)) queue.push_back(k.b);
      if (k.b == c && !done.count(k.a)) queue.push_back(k.a);
    }
  };
  for (int c : changed) enqueuePartners(c);
  if (mode == AdaptMode::Local) {
    // Every partner adapts to the changed curves alone: its other connection points stay.
    const std::set<int> partners(queue.begin(), queue.end());
    for (int d : partners) {
      adaptCurve(s, d, targetsOf(s, d, done), false);
      moved.insert(d);
    }
  } else {
    while (!queue.empty()) {
      const int d = queue.front();
      queue.pop_front();
      if (done.count(d)) continue;
      adaptCurve(s, d, targetsOf(s, d, done), true);
      done.insert(d);
      moved.insert(d);
      enqueuePartners(d);
    }
  }
  checkConnections(s);
  if (adapted) adapted->assign(moved.begin(), moved.end());
  return s;
}

Sketch refineSketchCurve(Sketch s, int curve) {
  checkCurveIndex(s, curve);
  refine(s, curve);
  return s;
}

void checkCurveIndex(const Sketch& sketch, int curve) {
  if (curve < 0 || curve >= static_cast<int>(sketch.curves.size()))
    throw InputError("the sketch has no curve " + std::to_string(curve) + " (it has " +
                     std::to_string(sketch.curves.size()) + ")");
}

}  // namespace cw::core
