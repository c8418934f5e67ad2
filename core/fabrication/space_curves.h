#pragma once
#include <Eigen/Geometry>
#include <vector>

namespace cw::core {

/** A round segment: every point within `radius` of the segment (a, b); a == b is a ball. The
 *  printed solid is the union of such capsules. Millimetres. */
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
  int curve = -1;  ///< the network curve it belongs to, -1 for a joint
};

/** A smooth space curve ready to be swept: points dense enough that the polyline is within the
 *  chord tolerance of the spline, and the tube radius. Millimetres. */
struct SpaceCurve {
  std::vector<Eigen::Vector3d> points;
  bool closed = false;
  double radius = 0.0;
};

/** Centripetal Catmull-Rom spline through `points` (closed curves wrap around; open ones keep
 *  their ends, with reflected end tangents), resampled so that no chord of the result is
 *  farther than `tolerance` from the spline. Consecutive coincident points are dropped first.
 *  Throws InputError for a non-finite point or a tolerance that is not positive. */
std::vector<Eigen::Vector3d> resampleCatmullRom(const std::vector<Eigen::Vector3d>& points, bool closed,
                                                double tolerance);

/** Point of the centripetal Catmull-Rom span from p1 to p2 at s in [0, 1] (p0 and p3 are its
 *  neighbours). Exposed for tests. */
Eigen::Vector3d catmullRomPoint(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                                const Eigen::Vector3d& p3, double s);

/** The capsules of a curve's polyline, one per segment (a single point gives one ball). */
void appendCurveCapsules(const SpaceCurve& curve, int curveIndex, std::vector<Capsule>& out);

}  // namespace cw::core
