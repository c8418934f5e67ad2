#pragma once
#include "core/mesh/control_mesh.h"
#include "core/mesh/mesh_topology.h"
#include "core/surface/surface_point.h"

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace cw::core {

/** The limit surface at one point: position, derivatives with respect to the base triangle's
 *  barycentric (u, v), and the unit normal (x_u x x_v, outward for a counter-clockwise face). */
struct SurfaceEval {
  Eigen::Vector3d x, xu, xv, xuu, xuv, xvv, normal;
};

/** The basis functions of the control vertices at one surface point, with their derivatives:
 *  x = sum_i w[i] * X(vertices[i]), x_u = sum_i wu[i] * X(vertices[i]), and so on. The same
 *  functions interpolate any per-vertex field (see LimitSurface::evaluateField). `vertices`
 *  is sorted and has no repeats; w sums to 1 and each derivative set to 0. */
struct BasisWeights {
  std::vector<int> vertices;
  std::vector<double> w, wu, wv, wuu, wuv, wvv;
};

/** A per-vertex scalar field on the limit surface: value and parametric gradient. */
struct FieldEval {
  double value = 0.0, du = 0.0, dv = 0.0;
};

/** Where a point falls in the evaluator's patch structure (for diagnostics and tests):
 *  subdivision depth of its sub-patch, whether that sub-triangle is a rotated (middle) one,
 *  and whether it is an end cap (a Gregory triangle at an irregular vertex) rather than an
 *  exact box-spline patch. */
struct PatchInfo {
  int depth = 0;
  bool rotated = false;
  bool endCap = false;
};

enum class TraceStatus {
  Completed,  ///< the whole step was travelled
  Boundary,   ///< stopped on a boundary edge (or boundary vertex) of the mesh
  Stalled,    ///< gave up after TraceOptions::maxCrossings triangle changes
};

struct TraceOptions {
  bool recordPath = false;   ///< fill TraceResult::path
  int maxCrossings = 100000;
};

/** The outcome of LimitSurface::trace. `direction` is the step carried along the path, in the
 *  frame of point.face and at full length: tracing from `point` by -direction retraces the path. */
struct TraceResult {
  SurfacePoint point;
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();
  double remaining = 0.0;  ///< fraction of the step not travelled (0 when Completed)
  TraceStatus status = TraceStatus::Completed;
  int edgeCrossings = 0;
  int vertexCrossings = 0;
  /** With recordPath: the start, every crossing point as expressed in the triangle entered,
   *  and the end. Consecutive entries share a triangle, so the path is straight between them. */
  std::vector<SurfacePoint> path;
};

struct ClosestPoint {
  SurfacePoint point;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double distance = 0.0;
};

struct RayHit {
  SurfacePoint point;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double t = 0.0;  ///< hit = origin + t * direction (direction as given, not normalised)
};

/** A triangulation of the limit surface for display and for mesh algorithms: every base
 *  triangle split into segments^2 triangles on a regular barycentric grid (segments =
 *  2^level), vertices shared along base edges, positions and normals on the limit surface. */
struct LimitTessellation {
  int level = 0;
  int segments = 1;
  VertexMatrix positions;           ///< limit positions
  VertexMatrix normals;             ///< unit limit normals
  FaceMatrix triangles;             ///< counter-clockwise, base face f owns rows [f s^2, (f+1) s^2)
  std::vector<SurfacePoint> params; ///< the surface point of each tessellation vertex

  /** The tessellation triangle holding p, and p's barycentric weights of its three corners. */
  std::pair<int, Eigen::Vector3d> locate(const SurfacePoint& p) const;
  /** The surface point at barycentric `bary` of tessellation triangle `triangle`. */
  SurfacePoint pointIn(int triangle, const Eigen::Vector3d& bary) const;
  /** The base face a tessellation triangle lies in. */
  int baseFace(int triangle) const { return triangle / (segments * segments); }
};

/** The Loop subdivision limit surface of a triangle control mesh (seed paper, sections 3.2 and
 *  3.5), evaluated with OpenSubdiv in double precision: exactly, except within
 *  2^-isolationLevel of irregular vertices (see Options). Points are SurfacePoints:
 *  a base triangle and barycentric (u, v). Boundaries follow OpenSubdiv's Loop boundary rule
 *  (boundary edges are creases; the boundary is the cubic B-spline of the boundary vertices).
 *
 *  All const member functions are safe to call concurrently from several threads. Bad input
 *  (face out of range, (u, v) outside the triangle, non-finite values) throws InputError. */
class LimitSurface {
public:
  struct Options {
    /** Adaptive isolation depth around irregular vertices. The surface is exact Loop except
     *  within 2^-isolationLevel (in parameter space) of an irregular vertex, where an end-cap
     *  patch takes over that matches the limit position and tangent plane at the vertex. */
    int isolationLevel = 6;
  };

  /** Validates `mesh` (triangle 2-manifold, see validateControlMesh) and builds the evaluator.
   *  Throws InputError for a mesh that is not a valid control mesh. */
  explicit LimitSurface(const ControlMesh& mesh);
  LimitSurface(const ControlMesh& mesh, const Options& options);
  ~LimitSurface();
  LimitSurface(LimitSurface&&) noexcept;
  LimitSurface& operator=(LimitSurface&&) noexcept;

  const ControlMesh& controlMesh() const;
  const FaceAdjacency& adjacency() const;
  int faceCount() const;
  /** Diagonal of the control mesh's bounding box: the length scale for tolerances. */
  double scale() const;

  /** Throws InputError unless p is a point of this surface; returns it with u, v clamped into
   *  the triangle when they are outside by rounding only (1e-12). */
  SurfacePoint checkedPoint(const SurfacePoint& p) const;

  SurfaceEval evaluate(const SurfacePoint& p) const;
  /** Batched evaluation: out[i] = evaluate(points[i]). Sizes must match. */
  void evaluate(std::span<const SurfacePoint> points, std::span<SurfaceEval> out) const;
  Eigen::Vector3d position(const SurfacePoint& p) const;

  BasisWeights basisWeights(const SurfacePoint& p) const;
  /** A scalar per control vertex, interpolated with the surface's own basis functions. */
  FieldEval evaluateField(std::span<const double> perVertex, const SurfacePoint& p) const;
  /** A per-vertex field prepared for many evaluations: its values at every patch point (the
   *  control vertices, then each refined and end-cap point by its stencil). Throws InputError
   *  for a wrong count or a value that is not finite. */
  std::vector<double> prepareField(std::span<const double> perVertex) const;
  /** The value of a prepared field at `p`: evaluateField's value, for the cost of one patch's
   *  weights (basisWeights gathers and merges the control vertices' weights every time). */
  double evaluatePreparedField(std::span<const double> prepared, const SurfacePoint& p) const;
  PatchInfo patchInfo(const SurfacePoint& p) const;

  /** The same point expressed in triangle `face`, if it lies there (on a shared edge or
   *  vertex, or face == p.face); std::nullopt otherwise. */
  std::optional<SurfacePoint> expressInFace(const SurfacePoint& p, int face) const;

  /** Moves p by the parametric step dp (in p.face's frame), crossing into neighbouring
   *  triangles as needed (section 3.5): at an edge the remaining step is carried over by
   *  solving J_k dp_k = J_l dp_l in the least-squares sense; through a vertex it continues in
   *  the triangle whose sector contains the 3D direction. On a boundary the point stops on
   *  the boundary and the result says so. */
  TraceResult trace(const SurfacePoint& start, const Eigen::Vector2d& dp,
                    const TraceOptions& options = {}) const;

  /** The nearest point of the limit surface to q: nearest point of a fine tessellation (AABB
   *  tree, built on first use), then Newton iterations in parameter space. */
  ClosestPoint closestPoint(const Eigen::Vector3d& q) const;
  /** First intersection of the ray with the limit surface, if any. */
  std::optional<RayHit> pick(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

  /** Limit tessellation with 2^level segments per base edge (level 0..8). */
  LimitTessellation tessellate(int level) const;
  /** The same, built once per level and kept (the view's surface: the opening worker builds it
   *  so that the GUI thread only draws it). */
  std::shared_ptr<const LimitTessellation> sharedTessellation(int level) const;
  /** Whether sharedTessellation(level) has been built already. */
  bool hasSharedTessellation(int level) const;

  struct Impl;

private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace cw::core
