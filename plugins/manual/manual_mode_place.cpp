// The Manual Layout mode's Place and Extrude: the curve a gesture describes, its live preview
// and the placement itself (one undo step, then the solver grows it).
#include "commands/document.h"
#include "core/library/curve_sampling.h"
#include "core/solver/curve_placement.h"
#include "core/solver/embedding_surface.h"
#include "core/solver/network_queries.h"
#include "core/solver/newton_solver.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "plugins/manual/manual_gesture.h"
#include "plugins/manual/manual_mode.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cw::plugins {

namespace {

// A placed curve is at least this share of the surface's size (a click without a drag).
constexpr double kMinimumPlaceShare = 0.04;

/** The library curve's rest polyline, centred on its bounding box and of unit size, so a
 *  curve's scale is its size in model units. */
std::vector<Eigen::Vector2d> unitPolyline(const core::LibraryCurve& curve) {
  std::vector<Eigen::Vector2d> pts = core::sampleRestState(curve).points;
  Eigen::Vector2d lo = pts.front(), hi = pts.front();
  for (const auto& p : pts) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  const double size = std::max((hi - lo).maxCoeff(), 1e-12);
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  for (auto& p : pts) p = (p - mid) / size;
  return pts;
}

/** The polyline moved so vertex 0 is at the origin and turned so the curve extends along +x
 *  (its chord for an open curve, its centroid for a closed one): an extruded curve grows away
 *  from the curve it starts on. */
std::vector<Eigen::Vector2d> startingAtFirstVertex(std::vector<Eigen::Vector2d> pts, bool closed) {
  const Eigen::Vector2d first = pts.front();
  for (auto& p : pts) p -= first;
  Eigen::Vector2d axis = pts.back();
  if (closed) {
    axis.setZero();
    for (const auto& p : pts) axis += p;
  }
  if (axis.norm() < 1e-12) return pts;
  const double a = -std::atan2(axis.y(), axis.x());
  const Eigen::Rotation2Dd r(a);
  for (auto& p : pts) p = r * p;
  return pts;
}

Eigen::Vector3d tangentAt(const core::EmbeddedCurve& curve, const std::vector<Eigen::Vector3d>& pos, double t) {
  const core::CurveLocation loc = core::locateOnCurve(curve.rest, t);
  return (pos[curve.rest.edgeEnd(loc.edge)] - pos[curve.rest.edgeStart(loc.edge)]).normalized();
}

}  // namespace

std::pair<Eigen::Vector3d, double> ManualMode::placement(const Gesture& g, double surfaceScale) {
  Eigen::Vector3d dir = g.dragPoint - g.pressPoint;
  const double size = std::max(dir.norm(), kMinimumPlaceShare * surfaceScale);
  if (dir.norm() < 1e-9 * surfaceScale) dir = g.viewDirection.unitOrthogonal();
  return {dir, size};
}

void ManualMode::updatePlacePreview() {
  preview_.clear();
  const auto& library = context_->document->library();
  auto surface = context_->document->surface();
  if (gesture_ && gesture_->tool == Tool::Place && !library.empty() && surface) {
    const core::LibraryCurve& lc = library.curves[std::clamp(libraryCurve_, 0, library.size() - 1)];
    const auto [dir, size] = placement(*gesture_, surface->scale());
    try {
      // Where the curve will grow to: its target size, along the drag.
      core::LimitSurfaceEmbedding emb(*surface);
      const core::ClosestPoint origin = surface->closestPoint(gesture_->pressPoint);
      const core::EmbeddedCurve c = core::makeEmbeddedCurve(emb, origin.point, dir, unitPolyline(lc), lc.closed, size);
      const double lift = 0.5 * network().parameters().rodRadius;
      for (const core::SurfacePoint& p : c.points) {
        const core::SurfaceEval e = surface->evaluate(p);
        preview_.push_back(e.x + lift * e.normal);
      }
      previewClosed_ = lc.closed;
    } catch (const core::InputError&) {
      preview_.clear();  // it does not fit here: release says why
    }
  }
  updateHighlight();
}

bool ManualMode::placeCurve(const ViewEvent&, bool extrude) {
  Gesture& g = *gesture_;
  const auto& library = context_->document->library();
  if (library.empty()) {
    status(tr("The curve library is empty: add a curve in the Curve Library first"));
    return false;
  }
  const int li = std::clamp(libraryCurve_, 0, library.size() - 1);
  const core::LibraryCurve& lc = library.curves[li];
  auto surface = context_->document->surface();
  core::LimitSurfaceEmbedding emb(*surface);
  try {
    std::vector<Eigen::Vector2d> poly = unitPolyline(lc);
    if (extrude) poly = startingAtFirstVertex(std::move(poly), lc.closed);
    const auto [dir, size] = placement(g, surface->scale());
    // Placed small and grown by the scale energy (section 4.1), so it starts clear of others.
    const double start = extrude ? 0.5 * size : 0.3 * size;
    beginAction(extrude ? tr("Extrude %1").arg(QString::fromStdString(lc.name))
                        : tr("Place %1").arg(QString::fromStdString(lc.name)));
    // An extruded curve that would start inside the curve it grows from is moved out along
    // the drag, a few rod radii at a time; the contact spring then closes the gap.
    const double dMin = network().parameters().dMin();
    std::string lastProblem;
    for (int attempt = 0; attempt < (extrude ? 6 : 1); ++attempt) {
      const double offset = attempt == 0 ? 0.0 : dMin * 4.0 * (1 << (attempt - 1));
      const core::ClosestPoint origin = surface->closestPoint(g.pressPoint + offset * dir.normalized());
      core::EmbeddedCurve curve = core::makeEmbeddedCurve(emb, origin.point, dir, poly, lc.closed, start);
      curve.targetScale = size;
      core::Network n = network();
      const int idx = n.addCurve(std::move(curve));
      if (extrude) {
        const auto pos = core::curvePositions(emb, n.curve(g.curve));
        const auto newPos = core::curvePositions(emb, n.curve(idx));
        core::Connection k;
        k.curveA = idx;
        k.tA = 0.0;
        k.curveB = g.curve;
        k.tB = g.t;
        const double c = std::clamp(tangentAt(n.curve(idx), newPos, 0.0).dot(tangentAt(n.curve(g.curve), pos, g.t)), -1.0, 1.0);
        k.angle = std::acos(c);  // keep the angle it was drawn at
        n.addConnection(k);
      }
      try {
        // The solver refuses a start that crosses another curve: no room here.
        core::NetworkSolver probe(emb, n, {idx});
      } catch (const core::InputError& err) {
        lastProblem = err.what();
        continue;
      }
      applyLive(n);
      commitAction();
      select(idx);
      restartSolver({idx});
      return true;
    }
    throw core::InputError(lastProblem);
  } catch (const core::InputError& err) {
    before_.reset();
    status(tr("Cannot place %1 here: %2").arg(QString::fromStdString(lc.name), QString::fromUtf8(err.what())));
    return false;
  }
}

}  // namespace cw::plugins
