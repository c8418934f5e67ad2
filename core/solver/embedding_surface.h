#pragma once
#include "core/surface/limit_surface.h"

#include <Eigen/Core>
#include <span>

namespace cw::core {

/** What the network solver needs from the surface its curves live in: evaluation with second
 *  derivatives at SurfacePoints, and tracing of parametric steps across triangles. The Loop
 *  limit surface is the real one (LimitSurfaceEmbedding); exact analytic surfaces
 *  (analytic_surfaces.h) let tests compare the mechanics with closed-form results.
 *  Implementations must be safe to call concurrently from several threads. */
class EmbeddingSurface {
public:
  virtual ~EmbeddingSurface() = default;
  virtual int faceCount() const = 0;
  /** Length scale of the surface (bounding-box diagonal). */
  virtual double scale() const = 0;
  /** out[i] = the surface at points[i]; the normal is x_u x x_v normalised. */
  virtual void evaluate(std::span<const SurfacePoint> points, std::span<SurfaceEval> out) const = 0;
  /** Moves p by the parametric step dp (in p.face's frame) across triangles (section 3.5). */
  virtual TraceResult trace(const SurfacePoint& p, const Eigen::Vector2d& dp) const = 0;
};

/** The LimitSurface as an EmbeddingSurface. Holds a reference: the surface must outlive it. */
class LimitSurfaceEmbedding final : public EmbeddingSurface {
public:
  explicit LimitSurfaceEmbedding(const LimitSurface& surface) : surface_(surface) {}
  int faceCount() const override;
  double scale() const override;
  void evaluate(std::span<const SurfacePoint> points, std::span<SurfaceEval> out) const override;
  TraceResult trace(const SurfacePoint& p, const Eigen::Vector2d& dp) const override;
  const LimitSurface& surface() const { return surface_; }

private:
  const LimitSurface& surface_;
};

/** Per-vertex data for the chain rule from 3D positions to the parametric DOFs p = (u, v):
 *  x(p), J = dx/dp, the second derivatives, the unit normal n(p) and N = dn/dp. */
struct VertexFrame {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 2> J = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Vector3d xuu = Eigen::Vector3d::Zero(), xuv = Eigen::Vector3d::Zero(), xvv = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  Eigen::Matrix<double, 3, 2> N = Eigen::Matrix<double, 3, 2>::Zero();
};

/** The frame from a surface evaluation. With m = x_u x x_v, n = m / |m| and
 *  dn/du = (I - n n^T) m_u / |m| with m_u = x_uu x x_v + x_u x x_uv (likewise for v): first
 *  derivatives of the normal need only second derivatives of the surface. */
VertexFrame makeVertexFrame(const SurfaceEval& e);

}  // namespace cw::core
