// Closest point and ray picking: a CGAL AABB tree over a fine limit tessellation finds the
// start, Newton iterations in parameter space (moving with trace) make it exact. CGAL's AABB
// headers compile slowly, so they stay in this file.
#include "core/surface/limit_surface_impl.h"

#include "core/util/input_error.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace cw::core {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 toPoint(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d toEigen(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }

/** Barycentric weights of the point of triangle (a, b, c) nearest to p (p lies on it). */
Eigen::Vector3d barycentricOf(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c) {
  Eigen::Matrix<double, 3, 2> m;
  m << b - a, c - a;
  const Eigen::Vector2d st = m.householderQr().solve(p - a);
  Eigen::Vector3d w(1.0 - st.x() - st.y(), st.x(), st.y());
  w = w.cwiseMax(0.0);
  return w / w.sum();
}

// Newton stops when a step moves the point by less than this fraction of the mesh size.
constexpr double kNewtonTolerance = 1e-13;
constexpr int kNewtonIterations = 60;

}  // namespace

struct SurfaceLocator {
  LimitTessellation tessellation;
  std::vector<Triangle> triangles;
  Tree tree;
};

const SurfaceLocator& LimitSurface::Impl::surfaceLocator(const LimitSurface& owner) const {
  std::call_once(locatorOnce, [&] {
    // About 20k triangles or more: close enough that Newton starts in the right basin.
    int level = 2;
    while (level < 5 && static_cast<double>(mesh.faceCount()) * (1 << (2 * level)) < 20000) ++level;
    auto l = std::make_shared<SurfaceLocator>();
    l->tessellation = owner.tessellate(level);
    const LimitTessellation& t = l->tessellation;
    l->triangles.reserve(t.triangles.rows());
    for (Eigen::Index i = 0; i < t.triangles.rows(); ++i)
      l->triangles.emplace_back(toPoint(t.positions.row(t.triangles(i, 0))), toPoint(t.positions.row(t.triangles(i, 1))),
                                toPoint(t.positions.row(t.triangles(i, 2))));
    l->tree.insert(l->triangles.cbegin(), l->triangles.cend());
    l->tree.build();
    l->tree.accelerate_distance_queries();
    locator = std::move(l);
  });
  return *locator;
}

namespace {

/** Is p on a boundary edge of its face? Returns the barycentric coordinate that is zero there. */
int boundaryCoordinate(const LimitSurface& s, const SurfacePoint& p) {
  const double b[3] = {1.0 - p.u - p.v, p.u, p.v};
  for (int c = 0; c < 3; ++c)
    if (b[c] <= 1e-12 && s.adjacency().neighbourFace[p.face][(c + 1) % 3] < 0) return c;
  return -1;
}

}  // namespace

ClosestPoint LimitSurface::closestPoint(const Eigen::Vector3d& q) const {
  if (!q.allFinite()) throw InputError("closest point: the query point has a non-finite coordinate");
  const SurfaceLocator& loc = impl_->surfaceLocator(*this);
  const auto [nearest, id] = loc.tree.closest_point_and_primitive(toPoint(q));
  const int tri = static_cast<int>(id - loc.triangles.cbegin());
  const auto corners = loc.tessellation.triangles.row(tri);
  SurfacePoint p = loc.tessellation.pointIn(
      tri, barycentricOf(toEigen(nearest), loc.tessellation.positions.row(corners[0]),
                         loc.tessellation.positions.row(corners[1]), loc.tessellation.positions.row(corners[2])));

  // Newton on E(p) = |x(p) - q|^2 / 2, with a backtracking line search on E.
  SurfaceEval e;
  impl_->evaluateChecked(p, e);
  for (int it = 0; it < kNewtonIterations; ++it) {
    const Eigen::Vector3d r = e.x - q;
    const Eigen::Matrix<double, 3, 2> j = jacobian(e);
    const Eigen::Vector2d g = j.transpose() * r;
    Eigen::Matrix2d h = j.transpose() * j;
    Eigen::Matrix2d curvature;
    curvature << r.dot(e.xuu), r.dot(e.xuv), r.dot(e.xuv), r.dot(e.xvv);
    if (const Eigen::Matrix2d full = h + curvature; full.determinant() > 0 && full.trace() > 0) h = full;
    Eigen::Vector2d step = -h.ldlt().solve(g);
    // The gradient that must vanish: all of it, or only its part along the boundary edge when
    // the step slides along one (the part across it does not vanish at a minimum on the rim).
    Eigen::Vector2d slide = Eigen::Vector2d::Zero();
    const auto stationarity = [&](const SurfaceEval& at) {
      const Eigen::Vector2d grad = jacobian(at).transpose() * (at.x - q);
      return slide.isZero() ? grad.norm() : std::abs(grad.dot(slide)) / (jacobian(at) * slide).norm();
    };
    // On a boundary edge, a step that leaves the surface slides along the edge instead.
    if (const int c = boundaryCoordinate(*this, p); c >= 0) {
      const double rate[3] = {-(step.x() + step.y()), step.x(), step.y()};
      if (rate[c] < 0) {
        static const Eigen::Vector2d along[3] = {{1, -1}, {0, 1}, {1, 0}};
        const Eigen::Vector2d t = along[c];
        const Eigen::Vector3d jt = j * t;
        const double second = t.x() * t.x() * r.dot(e.xuu) + 2 * t.x() * t.y() * r.dot(e.xuv) +
                              t.y() * t.y() * r.dot(e.xvv);
        const double curv = jt.squaredNorm() + second > 0 ? jt.squaredNorm() + second : jt.squaredNorm();
        step = -(jt.dot(r) / curv) * t;
        slide = t;
      }
    }
    bool moved = false;
    const double current = stationarity(e);
    for (double alpha = 1.0; alpha > 1e-6; alpha *= 0.5) {
      const TraceResult tr = trace(p, alpha * step);
      SurfaceEval trial;
      impl_->evaluateChecked(tr.point, trial);
      // The change of |x - q|^2 from the displacement itself (comparing the two squared
      // distances would lose it in rounding far from the surface); close to the minimum, where
      // even that is below rounding, a smaller (projected) gradient decides.
      const Eigen::Vector3d dx = trial.x - e.x;
      if (dx.dot(dx + 2 * r) <= 0 || stationarity(trial) < 0.5 * current) {
        moved = dx.norm() > kNewtonTolerance * impl_->scale;
        p = tr.point, e = trial;
        break;
      }
    }
    if (!moved) break;
  }
  return {p, e.x, (e.x - q).norm()};
}

std::optional<RayHit> LimitSurface::pick(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  if (!origin.allFinite() || !direction.allFinite())
    throw InputError("pick: the ray has a non-finite coordinate");
  if (direction.squaredNorm() == 0) throw InputError("pick: the ray direction is zero");
  const SurfaceLocator& loc = impl_->surfaceLocator(*this);
  const auto hit = loc.tree.first_intersection(Kernel::Ray_3(toPoint(origin), toPoint(origin + direction)));
  if (!hit) return std::nullopt;
  Eigen::Vector3d start;
  if (const auto* point = boost::get<Kernel::Point_3>(&hit->first)) start = toEigen(*point);
  else start = toEigen(boost::get<Kernel::Segment_3>(hit->first).source());
  const int tri = static_cast<int>(hit->second - loc.triangles.cbegin());
  const auto corners = loc.tessellation.triangles.row(tri);
  SurfacePoint p = loc.tessellation.pointIn(
      tri, barycentricOf(start, loc.tessellation.positions.row(corners[0]), loc.tessellation.positions.row(corners[1]),
                         loc.tessellation.positions.row(corners[2])));
  double t = (start - origin).dot(direction) / direction.squaredNorm();

  // Newton on x(u, v) - (origin + t direction) = 0.
  SurfaceEval e;
  impl_->evaluateChecked(p, e);
  bool converged = false;
  for (int it = 0; it < kNewtonIterations; ++it) {
    const Eigen::Vector3d f = e.x - (origin + t * direction);
    if (f.norm() <= 1e-12 * impl_->scale) {
      converged = true;
      break;
    }
    Eigen::Matrix3d j;
    j << e.xu, e.xv, -direction;
    const Eigen::Vector3d step = -j.partialPivLu().solve(f);
    if (!step.allFinite()) break;
    const TraceResult tr = trace(p, step.head<2>());
    if (tr.status != TraceStatus::Completed) break;  // off an open mesh's edge
    p = tr.point;
    t += step.z();
    impl_->evaluateChecked(p, e);
  }
  if (!converged || t < 0) {
    // Grazing rays or an edge of an open mesh: the tessellation's hit, lifted to the surface.
    p = loc.tessellation.pointIn(
        tri, barycentricOf(start, loc.tessellation.positions.row(corners[0]), loc.tessellation.positions.row(corners[1]),
                           loc.tessellation.positions.row(corners[2])));
    impl_->evaluateChecked(p, e);
    t = (e.x - origin).dot(direction) / direction.squaredNorm();
  }
  return RayHit{p, e.x, e.normal, t};
}

}  // namespace cw::core
