#pragma once
#include "core/mesh/control_mesh.h"
#include "core/mesh/mesh_topology.h"
#include "core/solver/embedding_surface.h"

namespace cw::core {

/** Exact surfaces parameterised over the triangles of a control mesh, with the same
 *  SurfacePoint convention and tracing rules as the limit surface. They let tests compare the
 *  solver with closed-form mechanics (a plane, a round sphere), which the Loop limit surface,
 *  being only close to a sphere, cannot. */
class MeshChartSurface : public EmbeddingSurface {
public:
  int faceCount() const override { return mesh_.faceCount(); }
  double scale() const override { return scale_; }
  void evaluate(std::span<const SurfacePoint> points, std::span<SurfaceEval> out) const override;
  TraceResult trace(const SurfacePoint& p, const Eigen::Vector2d& dp) const override;
  const ControlMesh& mesh() const { return mesh_; }
  virtual SurfaceEval evaluate(const SurfacePoint& p) const = 0;

protected:
  explicit MeshChartSurface(const ControlMesh& mesh);
  /** The point of face f at barycentric (u, v) on the flat control triangle. */
  Eigen::Vector3d flatPoint(const SurfacePoint& p) const;

  ControlMesh mesh_;
  FaceAdjacency adjacency_;
  double scale_ = 1.0;
};

/** A planar control mesh as a surface: x(u, v) is the flat triangle itself. Throws InputError
 *  if the mesh's vertices are not coplanar (1e-12 of its size). */
class PlanarMeshSurface final : public MeshChartSurface {
public:
  explicit PlanarMeshSurface(const ControlMesh& mesh);
  using MeshChartSurface::evaluate;
  SurfaceEval evaluate(const SurfacePoint& p) const override;
};

/** The sphere of radius r about the origin, charted by central projection of the control
 *  mesh's triangles: x(u, v) = r y / |y| with y the flat point. Every face must be seen from
 *  the origin counter-clockwise (as an icosphere's are). */
class ProjectedSphereSurface final : public MeshChartSurface {
public:
  ProjectedSphereSurface(const ControlMesh& mesh, double radius);
  using MeshChartSurface::evaluate;
  SurfaceEval evaluate(const SurfacePoint& p) const override;
  double radius() const { return radius_; }

private:
  double radius_;
};

}  // namespace cw::core
