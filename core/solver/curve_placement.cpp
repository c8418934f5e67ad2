#include "core/solver/curve_placement.h"

#include "core/util/input_error.h"

#include <Eigen/Dense>
#include <cmath>

namespace cw::core {

SurfacePoint walkToNearest(const EmbeddingSurface& surface, const SurfacePoint& start, const Eigen::Vector3d& target,
                           bool* onBoundary) {
  SurfacePoint p = start;
  bool boundary = false;
  for (int it = 0; it < 100; ++it) {
    SurfaceEval e;
    surface.evaluate({&p, 1}, {&e, 1});
    const VertexFrame f = makeVertexFrame(e);
    const Eigen::Vector3d r = target - f.x;
    const Eigen::Vector2d dp = (f.J.transpose() * f.J).ldlt().solve(f.J.transpose() * r);
    const double move = (f.J * dp).norm();
    if (!(move > 1e-14 * surface.scale())) break;
    const TraceResult t = surface.trace(p, dp);
    p = t.point;
    boundary = t.status == TraceStatus::Boundary;
    if (boundary) break;
  }
  if (onBoundary) *onBoundary = boundary;
  return p;
}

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
  std::vector<SurfacePoint> points;
  SurfacePoint from = center;
  for (std::size_t i = 0; i < polyline.size(); ++i) {
    const Eigen::Vector2d& q = polyline[i];
    const Eigen::Vector3d target = f.x + scale * (q.x() * t1 + q.y() * t2);
    bool boundary = false;
    from = walkToNearest(surface, from, target, &boundary);
    if (boundary) throw InputError("curve placement: vertex " + std::to_string(i) + " falls beyond the surface boundary");
    points.push_back(from);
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
