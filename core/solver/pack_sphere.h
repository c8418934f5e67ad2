#pragma once
#include "core/mesh/control_mesh.h"
#include "core/solver/network.h"
#include "core/solver/newton_solver.h"

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace cw::core {

/** The circle-packing experiment of section 6.1 (Table 1). */
struct PackSphereOptions {
  int curves = 13;
  int iterations = 500;
  double coverage = 1.5;    ///< the circles' flat areas sum to this times the surface's area
  int vertices = 39;        ///< per circle (2 DOFs each, plus the scale)
  int meshLevel = 3;        ///< icosphere subdivision of the control mesh
  double rodRadius = 0.01;  ///< d_min = rodRadius / 2
  double dMax = 0.02;
  /** Start radius as a fraction of half the smallest distance between two circle centres. */
  double startFraction = 0.5;
  HessianModel hessianModel = SolverSettings{}.hessianModel;
};

struct PackSphereResult {
  ControlMesh mesh;
  Network network{0};     ///< the final state
  int dofs = 0;
  double targetScale = 0;
  double surfaceArea = 0;
  std::vector<double> energy;              ///< after each iteration
  std::vector<double> secondsPerIteration; ///< wall time of each solver step
  double totalSeconds = 0;                 ///< set-up and all steps
  double minCurveDistance = 0;             ///< over the whole run
  double dMin = 0;
  int intersectionCuts = 0;
  int rejectedSteps = 0;
};

/** The experiment's starting point: the control mesh, its limit surface, and the network of
 *  small circles with their target scale. */
struct PackSphereSetup {
  ControlMesh mesh;
  std::unique_ptr<LimitSurface> limit;
  std::unique_ptr<LimitSurfaceEmbedding> surface;
  Network network{0};
  double targetScale = 0;
  double surfaceArea = 0;
};

/** Builds the start of packSphere (below). Throws InputError for bad options. */
PackSphereSetup makePackSphere(const PackSphereOptions& options);

/** Area of a surface by quadrature: every triangle split into 8 x 8 parametric sub-triangles,
 *  |x_u x x_v| at their centroids (error O(h^2)). */
double surfaceArea(const EmbeddingSurface& surface);

/** The target scale of a packing: the circumradius at which `curves` flat regular polygons of
 *  `vertices` vertices cover `coverage` times `area`. */
inline double coverageTargetScale(double coverage, double area, int curves, int vertices) {
  const double polygonArea = 0.5 * vertices * std::sin(2 * M_PI / vertices);
  return std::sqrt(coverage * area / (curves * polygonArea));
}

/** N points spread evenly (Fibonacci lattice) over the sphere of directions. */
std::vector<Eigen::Vector3d> fibonacciDirections(int n);

/** Circles of `vertices` vertices at N evenly spread points of the Loop limit of an icosphere,
 *  started small and grown by the scale energy toward the target scale (all circles' flat
 *  areas = coverage x surface area), for `iterations` Newton steps. `progress` is called after
 *  each step and may return false to stop. Throws InputError for bad options. */
PackSphereResult packSphere(const PackSphereOptions& options,
                            const std::function<bool(int, const StepReport&)>& progress = {});

}  // namespace cw::core
