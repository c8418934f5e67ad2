#pragma once
#include "core/mesh/control_mesh.h"
#include "core/solver/network.h"
#include "core/solver/newton_solver.h"
#include "core/solver/pack_shapes.h"
#include "core/surface/geodesic_distance.h"
#include "core/surface/limit_surface.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace cw::core {

/** The size a packing is computed at: the bounding-box diagonal of the unit sphere, where
 *  section 6.1's default stiffnesses and pack-sphere's rod sizes are set. */
inline constexpr double kPackReferenceScale = 3.4641016151377544;  // 2 sqrt(3)

/** How the packing's centres are chosen. */
enum class PackSeeding {
  DartThrowing,   ///< Poisson-disk samples, spaced by the sizing field, from the seed
  FarthestPoint,  ///< each centre the point farthest from those before (one size only)
};

/** The energy's fall over this many iterations is what the stop criterion measures. */
inline constexpr int kPackSettleWindow = 10;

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
  /** Without a sizing field, the curves' flat areas at their target size sum to this times
   *  the surface's area. */
  double coverage = 1.5;
  int vertices = 39;      ///< per circle (2 DOFs each, plus the scale)
  /** The kinds of curves and their shares; empty: circles of `vertices` vertices. */
  std::vector<PackShape> shapes;
  /** A target size per control vertex, in model units (a curve's scale: the radius of the
   *  circle of its area); empty: one size for all, from `coverage`. */
  std::vector<double> sizing;
  /** With a sizing field, instead of `curves`: this fraction, in (0, 1], of as many curves as
   *  dart throwing fits at the painted sizes (0: use `curves`). */
  double density = 0;
  PackSeeding seeding = PackSeeding::DartThrowing;
  std::uint64_t seed = 1;  ///< of the dart throwing, the mix and the random orientation
  PackOrientation orientation = PackOrientation::Fixed;
  Eigen::Vector3d fixedDirection = Eigen::Vector3d::UnitZ();
  /** Stop once the energy falls by less than this fraction of itself over kPackSettleWindow
   *  iterations (0: run all `iterations`). */
  double untilRelativeChange = 0;
  int threads = 0;  ///< the solver's (SolverSettings::threads); the result does not depend on it
  /** Curves that stay where they are and are packed around (the designer's hand-placed ones),
   *  on the same mesh, in model units; their connections, pins and locks are kept. */
  std::optional<Network> keepOuts;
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
  Network network{0};                 ///< the keep-outs (first), then the packed curves
  int keptCurves = 0;                 ///< curves [0, keptCurves) are the keep-outs
  std::vector<SurfacePoint> centres;  ///< packed curve i is laid around centres[i]
  std::vector<int> shapeOf;           ///< the index into the options' shapes of each packed curve
  double targetScale = 0;             ///< the mean of the packed curves' targets
  int seedAttempts = 0;               ///< darts thrown
  double surfaceArea = 0;
  double minCentreDistance = 0;       ///< 3D, between two centres (+inf for one curve)
  int shrunkCurves = 0;               ///< curves started smaller to keep clear of others or of folds
};

struct PackSurfaceResult {
  Network network{0};  ///< the final state, in the model's units: keep-outs first, as in the setup
  int keptCurves = 0;
  std::vector<SurfacePoint> centres;
  std::vector<int> shapeOf;
  int dofs = 0;
  double targetScale = 0;
  double surfaceArea = 0;
  /** After each iteration. The energy does not depend on the model's units (see above). */
  std::vector<double> energy;
  /** After each iteration: the packed curves' flat areas at their scale over the surface area. */
  std::vector<double> coverage;
  std::vector<double> secondsPerIteration; ///< wall time of each solver step
  double totalSeconds = 0;                 ///< set-up and all steps
  double minCurveDistance = 0;             ///< over the whole run
  double dMin = 0;
  int intersectionCuts = 0;
  int rejectedSteps = 0;
  int shrunkCurves = 0;
  bool converged = false;  ///< stopped early: the gradient fell below the solver's tolerance
  bool cancelled = false;  ///< stopped early by the progress callback
  bool settled = false;    ///< stopped by untilRelativeChange
};

/** What the progress callback of packSurface sees after each iteration. The network is the
 *  solver's, on `surface`: the mesh's limit surface at the reference size (see
 *  PackSurfaceOptions). */
struct PackStep {
  int iteration = 0;
  const StepReport& report;
  const Network& network;
  const LimitSurface& surface;
  double coverage = 0;
};
using PackProgress = std::function<bool(const PackStep&)>;
/** A long set-up's progress, a fraction in [0, 1]; false asks it to stop. */
using PackProgressFraction = std::function<bool(double)>;

/** The network parameters of a packing on a surface with bounding-box diagonal `scale` (rod
 *  radius, d_max, stiffnesses and connection clearance, scaled as described above). Throws
 *  InputError for bad values. */
NetworkParameters packParameters(double scale, const PackSurfaceOptions& options);

/** The tessellation level makePackSurface samples at for `curves` curves (see sampleLevel). */
int packSampleLevel(const LimitSurface& surface, int curves);

/** A sizing field on a limit surface, prepared once (LimitSurface::prepareField) for the many
 *  evaluations of a packing. Keeps a reference to `surface`. */
class SizingSampler {
public:
  SizingSampler(const LimitSurface& surface, std::span<const double> sizing);
  /** The size at `p`, interpolated by the subdivision basis. */
  double at(const SurfacePoint& p) const;
  /** A curve's target scale: the field's average over the curve's vertices, each weighted by
   *  its Voronoi length in 3D (seed paper, section 4.3). */
  double curve(const EmbeddedCurve& curve) const;

private:
  const LimitSurface& surface_;
  std::vector<double> prepared_;
};

/** SizingSampler(surface, sizing).at(p), for a single evaluation. */
double sizingAt(const LimitSurface& surface, std::span<const double> sizing, const SurfacePoint& p);
/** SizingSampler(surface, sizing).curve(curve), for a single curve. */
double curveSizing(const LimitSurface& surface, std::span<const double> sizing, const EmbeddedCurve& curve);

/** The packed curves' flat area at their scale (shape area times scale squared, summed over
 *  curves [first, end)) over `surfaceArea`. */
double packCoverage(const Network& net, int first, double surfaceArea);

/** What a packing does after each step of its growth, in packSurface and in the workstation's
 *  live solver: the packed curves' targets follow the sizing field where they are now, and the
 *  stop criterion (untilRelativeChange over kPackSettleWindow steps) and an iteration limit end
 *  the run. Lengths in the solver's units; keeps a reference to `surface`. */
class PackGrowth {
public:
  /** `sizing` per control vertex (empty: the targets stay) for the targets of `curves`;
   *  `maxIterations` 0: no limit. */
  PackGrowth(const LimitSurface& surface, std::vector<double> sizing, std::vector<int> curves,
             double untilRelativeChange, int maxIterations);
  /** After a step that was not rejected (`iterations` steps so far): retargets the solver;
   *  false when the run is done. */
  bool afterStep(NetworkSolver& solver, int iterations);
  bool settled() const { return settled_; }

private:
  std::optional<SizingSampler> sizing_;
  std::vector<int> curves_;
  double until_;
  int maxIterations_;
  std::vector<double> energy_;
  bool settled_ = false;
};

/** N points spread over the surface by farthest-point sampling with geodesic distances (the
 *  heat method of `geodesics`): each point is the centroid of the tessellation triangle
 *  farthest from the points before it (and from the mesh boundary, if any). The first is the
 *  one farthest from tessellation vertex 0. Deterministic. Throws InputError for n < 1 or n
 *  above the tessellation's triangle count. */
std::vector<SurfacePoint> farthestPointSamples(const GeodesicDistance& geodesics, int n);

/** Small curves at dart-throwing (or farthest-point) samples, each laid flat on the surface as
 *  section 4.1 does along its orientation and started at startFraction of half the distance to
 *  the nearest other centre; a curve is halved (up to 6 times) while it comes within d_max of
 *  another curve or keep-out, crosses the boundary or is strained by more than 20% by the
 *  surface's curvature. Throws InputError for bad options (a bad sizing value or count, a bad
 *  weight, an open shape), an invalid mesh, or when the curves do not fit: the surface holds
 *  fewer at the requested sizes (the message says how many), the target radius would be below
 *  3 rod radii, or curves cannot be started apart. */
PackSurfaceSetup makePackSurface(const ControlMesh& mesh, const PackSurfaceOptions& options);
/** The same, telling `progress` how far the seeding is (the share of the curves placed); nullopt
 *  when it returned false, and nothing is kept. */
std::optional<PackSurfaceSetup> makePackSurface(const ControlMesh& mesh, const PackSurfaceOptions& options,
                                                const PackProgressFraction& progress);

/** makePackSurface, then up to `iterations` Newton steps of the network solver growing the
 *  curves toward their target scales (with a sizing field, recomputed from the field after
 *  every step as the curves move); keep-outs do not move. `progress` is called after each step
 *  and may return false to stop; the run also stops when the solver has converged or the
 *  stop criterion is met. Throws InputError as makePackSurface does. */
PackSurfaceResult packSurface(const ControlMesh& mesh, const PackSurfaceOptions& options,
                              const PackProgress& progress = {});

}  // namespace cw::core
