#pragma once
#include "core/fabrication/space_curves.h"

#include <vector>

namespace cw::core {

/** Where two curves are joined on purpose (a connection): their two points, millimetres. */
struct CurveJoint {
  int curveA = -1, curveB = -1;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
};

/** A place where two tubes come closer than they should without being joined there: they fuse
 *  into an unplanned joint, or print as a thin bridge or a gap the printer cannot resolve. */
struct NearMiss {
  int curveA = -1, curveB = -1;  ///< curveA <= curveB (equal: a curve that comes back to itself)
  double tA = 0.0, tB = 0.0;     ///< mm of arc length along each swept curve to the closest points
  Eigen::Vector3d pointA = Eigen::Vector3d::Zero(), pointB = Eigen::Vector3d::Zero();  ///< mm
  double centreDistance = 0.0;   ///< between the two centre lines, mm
  double gap = 0.0;              ///< between the tube surfaces (negative: they overlap), mm
  bool fused() const { return gap < 0; }
  Eigen::Vector3d location() const { return 0.5 * (pointA + pointB); }
};

/** Every place where two tubes (of radii rA, rB) come within rA + rB + `gapMm` of each other,
 *  one entry per place (the closest pair of points of a run of close pairs), sorted by gap.
 *  A run that reaches one of the joints between its two curves is that joint, not a near miss.
 *  A curve near itself counts when the two points are far apart along it. */
std::vector<NearMiss> findNearMisses(const std::vector<SpaceCurve>& curves, const std::vector<CurveJoint>& joints,
                                     double gapMm);

}  // namespace cw::core
