#pragma once
#include "core/solver/network.h"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <set>
#include <vector>

namespace cw::core { class LimitSurface; }

namespace cw::views {

/** How a curve is drawn: the designer reads selection, solver activity and locks from colour. */
enum class CurveState { Idle, Active, Selected, Locked, Preview };
/** The colour a curve in that state is drawn in (RGB in [0, 1]); the view's legend names them. */
std::array<double, 3> curveStateColour(CurveState state);

/** A network as the 3D view draws it: plain 3D data, no solver types. */
struct NetworkDisplay {
  struct Curve {
    std::vector<Eigen::Vector3d> points;
    bool closed = false;
    CurveState state = CurveState::Idle;
  };
  std::vector<Curve> curves;
  std::vector<Eigen::Vector3d> connections;  ///< contact points
  std::vector<Eigen::Vector3d> pins;
  std::optional<Eigen::Vector3d> marker;     ///< a pending pick (first point of a connection)
  double radius = 0.01;                      ///< tube radius, model units

  bool empty() const { return curves.empty(); }
};

/** What drawing a NetworkDisplay did to the curves: tube actors made anew, and tubes whose
 *  points moved (updated in place). */
struct NetworkUpdate {
  int rebuilt = 0;
  int moved = 0;
};

/** What the editor wants highlighted. */
struct NetworkHighlight {
  std::optional<int> selected;
  std::set<int> active;  ///< curves the solver moves
  std::optional<Eigen::Vector3d> marker;
  std::vector<Eigen::Vector3d> preview;  ///< drawn after the network's curves, as CurveState::Preview
  bool previewClosed = false;
};

/** A curve's points as the view draws them: evaluated on the limit surface and lifted by half
 *  the radius along the normal, so tubes sit on the surface instead of inside it. */
std::vector<Eigen::Vector3d> displayPoints(const core::EmbeddedCurve& curve, const core::LimitSurface& surface,
                                           double radius);

/** The display of a network whose curves' points (displayPoints, one list per curve) are
 *  known: each curve's state from the highlight, connection and pin markers, and the
 *  highlight's preview, if any, last. Cheap: no surface evaluation. */
NetworkDisplay composeNetworkDisplay(const core::Network& network, std::vector<std::vector<Eigen::Vector3d>> points,
                                     const NetworkHighlight& highlight, double radius);

/** Evaluates a network's curves on the limit surface (displayPoints) and composes them. */
NetworkDisplay makeNetworkDisplay(const core::Network& network, const core::LimitSurface& surface,
                                  const NetworkHighlight& highlight, double radius);

}  // namespace cw::views
