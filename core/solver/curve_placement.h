#pragma once
#include "core/solver/curve_model.h"
#include "core/solver/embedding_surface.h"

#include <Eigen/Core>
#include <vector>

namespace cw::core {

/** Lays a planar polyline on the surface around `center`: the polyline's x axis goes along
 *  `direction` projected into the tangent plane (its y axis is n x x, so counter-clockwise
 *  turns in the plane are counter-clockwise seen from outside), and each vertex is reached by
 *  tracing from the centre along the parametric step whose tangent vector is the vertex's
 *  scaled offset. Returns one SurfacePoint per polyline vertex. Throws InputError when the
 *  direction is parallel to the normal or a trace runs into the mesh boundary. */
std::vector<SurfacePoint> placePolyline(const EmbeddingSurface& surface, const SurfacePoint& center,
                                        const Eigen::Vector3d& direction, const std::vector<Eigen::Vector2d>& polyline,
                                        double scale);

/** An embedded curve from a planar polyline placed as above, with its rest state. */
EmbeddedCurve makeEmbeddedCurve(const EmbeddingSurface& surface, const SurfacePoint& center,
                                const Eigen::Vector3d& direction, const std::vector<Eigen::Vector2d>& polyline,
                                bool closed, double scale);

/** A regular n-gon of radius 1 (counter-clockwise, vertex 0 on the x axis). */
std::vector<Eigen::Vector2d> regularPolygon(int n);

}  // namespace cw::core
