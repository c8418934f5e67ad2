#pragma once
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace cw::core {

/** Progress of a long analysis: called with the fraction done in [0, 1]; returning false asks
 *  the computation to stop (it then returns no result). Called from the computing thread. */
using AnalysisProgress = std::function<bool(double fraction)>;

/** A curve in 3D, in millimetres: its points in order, open or closed (a closed curve does not
 *  repeat its first point). Optionally one unit surface normal per point; probing loads act
 *  along it. */
struct Polyline3 {
  std::vector<Eigen::Vector3d> points;
  bool closed = false;
  std::vector<Eigen::Vector3d> normals;  ///< empty, or one per point
};

/** A place on a curve: the curve's index and the arc length t (mm) along its polyline from
 *  point 0 (for a closed curve t in [0, length), t = length is point 0 again). */
struct RodSite {
  int curve = -1;
  double t = 0.0;
  bool operator==(const RodSite&) const = default;
};

/** Curve sites that are rigidly joined: printed as one piece, modelled as one rigid body
 *  (section 5.1 of the seed paper). One member is allowed (an anchor, e.g. a clamp). */
struct Junction {
  std::vector<RodSite> members;
};

/** g/cm^3 (how densities are quoted) to the t/mm^3 of RodMaterial. */
inline constexpr double kTonnesPerMm3PerGPerCm3 = 1e-9;

/** Isotropic linear-elastic material. Defaults: PA12 as laser sintered. Units: MPa (N/mm^2) and
 *  t/mm^3, so that with millimetres and newtons the time unit is the second and eigenvalues of
 *  the modal analysis are angular frequencies squared in 1/s^2. */
struct RodMaterial {
  double youngsModulus = 1700.0;  ///< E, MPa
  double poissonRatio = 0.4;      ///< nu
  double density = 1.01e-9;       ///< rho, t/mm^3 (1.01 g/cm^3)
  double shearModulus() const { return youngsModulus / (2.0 * (1.0 + poissonRatio)); }
};

/** Everything the structural analysis needs, in plain 3D data: curves in mm, the rigid junctions
 *  between them, the material and the printed rod radius (circular cross-section). */
struct RodNetworkInput {
  std::vector<Polyline3> curves;
  std::vector<Junction> junctions;
  RodMaterial material;
  double rodRadius = 0.5;  ///< mm

  /** Length of curve c's polyline (including the closing edge of a closed curve). */
  double curveLength(int c) const;
  /** Point of curve c at arc length t (linear along the polyline; clamped for open curves,
   *  periodic for closed ones). */
  Eigen::Vector3d pointAt(int c, double t) const;
};

/** Throws InputError naming the problem: no curves, a curve with too few points (2 open, 3
 *  closed), a non-finite coordinate, a zero-length edge, a curve turning back on itself, normals
 *  of the wrong count or not unit, a junction without members or with a site off its curve, or a
 *  material or radius that is not positive and finite (Poisson ratio in (-1, 0.5)). */
void validateRodInput(const RodNetworkInput& input);

}  // namespace cw::core
