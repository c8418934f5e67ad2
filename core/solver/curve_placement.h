#pragma once
#include "core/solver/curve_model.h"
#include "core/solver/embedding_surface.h"

#include <Eigen/Core>
#include <vector>

namespace cw::core {

/** Lays a planar polyline on the surface around `center` as section 4.1 does: the polyline,
 *  scaled, is put in the tangent plane at the centre (its x axis along `direction` projected
 *  into the plane, its y axis n x x, so counter-clockwise turns stay counter-clockwise seen
 *  from outside) and each vertex is projected to the nearest surface point. The projection
 *  walks from the previous vertex (Gauss-Newton steps along surface traces), so it stays on the
 *  sheet the curve is drawn on. Returns one SurfacePoint per polyline vertex. Throws InputError
 *  when the direction is parallel to the normal or a vertex falls beyond the mesh boundary. */
std::vector<SurfacePoint> placePolyline(const EmbeddingSurface& surface, const SurfacePoint& center,
                                        const Eigen::Vector3d& direction, const std::vector<Eigen::Vector2d>& polyline,
                                        double scale);

/** The surface point nearest to `target`, found by walking from `start`: Gauss-Newton steps
 *  dp = (J^T J)^-1 J^T (target - x) along surface traces, until the residual is normal to the
 *  surface. Sets `onBoundary` when the walk ended on the mesh boundary. */
SurfacePoint walkToNearest(const EmbeddingSurface& surface, const SurfacePoint& start, const Eigen::Vector3d& target,
                           bool* onBoundary = nullptr);

/** An embedded curve from a planar polyline placed as above, with its rest state. */
EmbeddedCurve makeEmbeddedCurve(const EmbeddingSurface& surface, const SurfacePoint& center,
                                const Eigen::Vector3d& direction, const std::vector<Eigen::Vector2d>& polyline,
                                bool closed, double scale);

/** A regular n-gon of radius 1 (counter-clockwise, vertex 0 on the x axis). */
std::vector<Eigen::Vector2d> regularPolygon(int n);

}  // namespace cw::core
