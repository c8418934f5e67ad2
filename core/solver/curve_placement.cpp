#include "core/solver/curve_placement.h"

#include "core/util/input_error.h"

#include <Eigen/Dense>
#include <cmath>

namespace cw::core {

std::vector<SurfacePoint> placePolyline(const EmbeddingSurface& surface, const SurfacePoint& center,
                                        const Eigen::Vector3d& direction, const std::vector<Eigen::Vector2d>& polyline,
                                        double scale) {
  SurfaceEval e;
  surface.evaluate({&center, 1}, {&e, 1});
  const VertexFrame f = makeVertexFrame(e);
  Eigen::Vector3d t1 = direction - direction.dot(f.n) * f.n;
  if (!(t1.norm() > 1e-12 * direction.norm()))
    throw InputError("curve placement: the direction is parallel to the surface normal");
  t1.normalize();
  const Eigen::Vector3d t2 = f.n.cross(t1);
  const Eigen::Matrix2d JtJ = f.J.transpose() * f.J;
  std::vector<SurfacePoint> points;
  for (const Eigen::Vector2d& q : polyline) {
    const Eigen::Vector3d offset = scale * (q.x() * t1 + q.y() * t2);
    const Eigen::Vector2d dp = JtJ.ldlt().solve(f.J.transpose() * offset);
    const TraceResult r = surface.trace(center, dp);
    if (r.status != TraceStatus::Completed)
      throw InputError("curve placement: the curve runs off the surface");
    points.push_back(r.point);
  }
  return points;
}

EmbeddedCurve makeEmbeddedCurve(const EmbeddingSurface& surface, const SurfacePoint& center,
                                const Eigen::Vector3d& direction, const std::vector<Eigen::Vector2d>& polyline,
                                bool closed, double scale) {
  EmbeddedCurve c;
  c.rest = makeRestShape(polyline, closed);
  c.points = placePolyline(surface, center, direction, polyline, scale);
  c.scale = scale;
  return c;
}

std::vector<Eigen::Vector2d> regularPolygon(int n) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
  return p;
}

}  // namespace cw::core
