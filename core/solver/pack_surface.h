#pragma once
#include "core/mesh/control_mesh.h"
#include "core/solver/network.h"
#include "core/solver/newton_solver.h"
#include "core/surface/geodesic_distance.h"
#include "core/surface/limit_surface.h"

#include <functional>
#include <vector>

namespace cw::core {

/** The size a packing is computed at: the bounding-box diagonal of the unit sphere, where
 *  section 6.1's default stiffnesses and pack-sphere's rod sizes are set. */
inline constexpr double kPackReferenceScale = 3.4641016151377544;  // 2 sqrt(3)

/** Deformable packing (seed paper, section 4.3) on any control mesh. The packing runs on a
 *  copy of the mesh scaled to kPackReferenceScale (bounding-box diagonal) and the result is
 *  scaled back, so the same options give the same packing whatever the model's units: rod
 *  sizes are fractions of the diagonal, and stiffnesses hold at the reference size (in the
 *  model's units stretching is divided by lambda = diagonal / kPackReferenceScale, the scale,
 *  contact and pull stiffnesses by lambda^2; bending, barrier and tangent terms are
 *  dimensionless; the connection clearance is multiplied by lambda). */
struct PackSurfaceOptions {
  int curves = 100;
  int iterations = 500;
  double coverage = 1.5;  ///< the circles' flat areas sum to this times the surface's area
  int vertices = 39;      ///< per circle (2 DOFs each, plus the scale)
  /** Rod radius over the bounding-box diagonal (default: pack-sphere's 0.01 on the unit
   *  sphere); d_min is half of it. */
  double rodRadius = 0.01 / kPackReferenceScale;
  double dMax = 0.02 / kPackReferenceScale;  ///< barrier range over the bounding-box diagonal
  /** Each circle starts at this fraction of half the distance from its centre to the nearest
   *  other centre (at most half the target scale). */
  double startFraction = 0.5;
  Stiffness stiffness;  ///< at the reference size
  /** Tessellation level of the geodesic sampling; -1 picks one with at least 10000 triangles
   *  and 100 per curve (at most level 4). */
  int sampleLevel = -1;
};

/** The packing's starting point, in the model's units: small circles at well-spread points,
 *  with their target scale. */
struct PackSurfaceSetup {
  Network network{0};
  std::vector<SurfacePoint> centres;  ///< curve i is laid around centres[i]
  double targetScale = 0;             ///< every curve's
  double surfaceArea = 0;
  double minCentreDistance = 0;       ///< 3D, between two centres (+inf for one curve)
  int shrunkCurves = 0;               ///< curves started smaller to keep clear of others or of folds
};

struct PackSurfaceResult {
  Network network{0};  ///< the final state, in the model's units
  std::vector<SurfacePoint> centres;
  int dofs = 0;
  double targetScale = 0;
  double surfaceArea = 0;
  /** After each iteration. The energy does not depend on the model's units (see above). */
  std::vector<double> energy;
  std::vector<double> secondsPerIteration; ///< wall time of each solver step
  double totalSeconds = 0;                 ///< set-up and all steps
  double minCurveDistance = 0;             ///< over the whole run
  double dMin = 0;
  int intersectionCuts = 0;
  int rejectedSteps = 0;
  int shrunkCurves = 0;
  bool converged = false;  ///< stopped early: the gradient fell below the solver's tolerance
  bool cancelled = false;  ///< stopped early by the progress callback
};

/** The network parameters of a packing on a surface with bounding-box diagonal `scale` (rod
 *  radius, d_max, stiffnesses and connection clearance, scaled as described above). Throws
 *  InputError for bad values. */
NetworkParameters packParameters(double scale, const PackSurfaceOptions& options);

/** The tessellation level makePackSurface samples at for `curves` curves (see sampleLevel). */
int packSampleLevel(const LimitSurface& surface, int curves);

/** N points spread over the surface by farthest-point sampling with geodesic distances (the
 *  heat method of `geodesics`): each point is the centroid of the tessellation triangle
 *  farthest from the points before it (and from the mesh boundary, if any). The first is the
 *  one farthest from tessellation vertex 0. Deterministic. Throws InputError for n < 1 or n
 *  above the tessellation's triangle count. */
std::vector<SurfacePoint> farthestPointSamples(const GeodesicDistance& geodesics, int n);

/** Small circles at farthest-point samples, each laid flat on the surface as section 4.1 does
 *  and started at startFraction of half the distance to the nearest other centre; a circle is
 *  halved (up to 6 times) while it comes within d_max of another curve, crosses the boundary
 *  or is strained by more than 20% by the surface's curvature. Throws InputError for bad
 *  options, an invalid mesh, or when the curves do not fit: the target radius would be below 3
 *  rod radii, or curves cannot be started apart. */
PackSurfaceSetup makePackSurface(const ControlMesh& mesh, const PackSurfaceOptions& options);

/** makePackSurface, then `iterations` Newton steps of the network solver growing the circles
 *  toward their target scale (the flat areas of all circles = coverage x surface area).
 *  `progress` is called after each step and may return false to stop; the run also stops when
 *  the solver has converged. Throws InputError as makePackSurface does. */
PackSurfaceResult packSurface(const ControlMesh& mesh, const PackSurfaceOptions& options,
                              const std::function<bool(int, const StepReport&)>& progress = {});

}  // namespace cw::core
