#include "views/network_display.h"

#include "core/surface/limit_surface.h"

namespace cw::views {

std::array<double, 3> curveStateColour(CurveState s) {
  switch (s) {
    case CurveState::Preview: return {0.20, 0.75, 0.35};
    case CurveState::Active: return {0.15, 0.45, 0.85};
    case CurveState::Selected: return {1.00, 0.55, 0.10};
    case CurveState::Locked: return {0.45, 0.45, 0.48};
    case CurveState::Idle: break;
  }
  return {0.55, 0.16, 0.12};
}

std::vector<Eigen::Vector3d> displayPoints(const core::EmbeddedCurve& curve, const core::LimitSurface& surface,
                                           double radius) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(curve.points.size());
  for (const auto& p : curve.points) {
    const core::SurfaceEval e = surface.evaluate(p);
    out.push_back(e.x + 0.5 * radius * e.normal);
  }
  return out;
}

NetworkDisplay composeNetworkDisplay(const core::Network& network, std::vector<std::vector<Eigen::Vector3d>> points,
                                     const NetworkHighlight& highlight, double radius) {
  NetworkDisplay d;
  d.radius = radius;
  d.marker = highlight.marker;
  for (int c = 0; c < network.curveCount(); ++c) {
    NetworkDisplay::Curve out;
    out.closed = network.curve(c).rest.closed;
    out.state = highlight.selected == c          ? CurveState::Selected
                : network.isLocked(c)            ? CurveState::Locked
                : highlight.active.count(c) != 0 ? CurveState::Active
                                                 : CurveState::Idle;
    out.points = std::move(points[c]);
    d.curves.push_back(std::move(out));
  }
  auto at = [&](int c, double t) {
    const core::CurveLocation loc = core::locateOnCurve(network.curve(c).rest, t);
    const auto& rest = network.curve(c).rest;
    return ((1 - loc.weight) * d.curves[c].points[rest.edgeStart(loc.edge)] +
            loc.weight * d.curves[c].points[rest.edgeEnd(loc.edge)]).eval();
  };
  for (const auto& k : network.connections()) d.connections.push_back(at(k.curveA, k.tA));
  for (const auto& p : network.pins()) d.pins.push_back(d.curves[p.curve].points[p.vertex]);
  if (!highlight.preview.empty())
    d.curves.push_back({highlight.preview, highlight.previewClosed, CurveState::Preview});
  return d;
}

NetworkDisplay makeNetworkDisplay(const core::Network& network, const core::LimitSurface& surface,
                                  const NetworkHighlight& highlight, double radius) {
  std::vector<std::vector<Eigen::Vector3d>> points;
  points.reserve(network.curveCount());
  for (const core::EmbeddedCurve& curve : network.curves()) points.push_back(displayPoints(curve, surface, radius));
  return composeNetworkDisplay(network, std::move(points), highlight, radius);
}

}  // namespace cw::views
