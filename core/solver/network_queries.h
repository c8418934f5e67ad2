#pragma once
#include "core/solver/embedding_surface.h"
#include "core/solver/network.h"

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace cw::core {

/** 3D positions of a curve's vertices on the surface. */
std::vector<Eigen::Vector3d> curvePositions(const EmbeddingSurface& surface, const EmbeddedCurve& curve);

/** The curve's points on the surface, lifted by `lift` along the normal (the view draws tubes
 *  of radius r through the points lifted by r / 2, so they sit on the surface). */
std::vector<Eigen::Vector3d> liftedCurvePositions(const EmbeddingSurface& surface, const EmbeddedCurve& curve,
                                                  double lift);

/** The rest arc-length parameter t of the point of the curve's polyline nearest to q (the
 *  polyline through `positions`, the curve's vertices in 3D). */
double nearestCurveParameter(const EmbeddedCurve& curve, const std::vector<Eigen::Vector3d>& positions,
                             const Eigen::Vector3d& q);

/** The vertex of the curve nearest to q. */
int nearestCurveVertex(const std::vector<Eigen::Vector3d>& positions, const Eigen::Vector3d& q);

/** The 3D point at rest parameter t, interpolated between its edge's vertices. */
Eigen::Vector3d pointAtParameter(const EmbeddedCurve& curve, const std::vector<Eigen::Vector3d>& positions, double t);

/** The neighbourhood that moves when `curve` is edited (seed paper, section 4.2): the curve,
 *  the curves connected to it, and the curves with a vertex within `distance` of one of its
 *  vertices; user-locked curves are left out. Sorted. */
std::vector<int> editNeighbourhood(const Network& network, const std::vector<std::vector<Eigen::Vector3d>>& positions,
                                   int curve, double distance);

/** The curves whose configuration (points or scale) differs between two networks that are
 *  otherwise the same (surface, parameters, curves' rest shapes and targets, connections,
 *  pins, pulls and locks), as a solver step changes a network; std::nullopt when anything else
 *  differs. Ascending. */
std::optional<std::vector<int>> movedCurves(const Network& before, const Network& after);

}  // namespace cw::core
