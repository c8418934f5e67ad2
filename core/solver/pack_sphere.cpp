#include "core/solver/pack_sphere.h"

#include "core/mesh/sample_meshes.h"
#include "core/solver/curve_placement.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>

namespace cw::core {
namespace {

// The point of the limit surface over the control triangle that the ray from the origin in
// direction `d` passes through (the icosphere's triangles are seen from the origin).
SurfacePoint chartPoint(const ControlMesh& mesh, const Eigen::Vector3d& d) {
  SurfacePoint best{-1, 0, 0};
  double bestScore = -1e300;
  for (int f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d c0 = mesh.vertices.row(mesh.faces(f, 0)), c1 = mesh.vertices.row(mesh.faces(f, 1)),
                          c2 = mesh.vertices.row(mesh.faces(f, 2));
    Eigen::Matrix3d A;
    A << d, -(c1 - c0), -(c2 - c0);
    const Eigen::Vector3d s = A.fullPivLu().solve(c0);  // lambda d = c0 + u (c1 - c0) + v (c2 - c0)
    if (!(s(0) > 0)) continue;
    // Most inside (largest smallest barycentric weight): robust on shared edges.
    const double score = std::min({s(1), s(2), 1 - s(1) - s(2)});
    if (score > bestScore) {
      bestScore = score;
      const double u = std::clamp(s(1), 0.0, 1.0);
      best = {f, u, std::clamp(s(2), 0.0, 1.0 - u)};
    }
  }
  return best;
}

}  // namespace

double surfaceArea(const EmbeddingSurface& surface) {
  constexpr int m = 8;
  std::vector<SurfacePoint> pts;
  for (int f = 0; f < surface.faceCount(); ++f)
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m - i; ++j) {
        pts.push_back({f, (i + 1.0 / 3) / m, (j + 1.0 / 3) / m});                   // upright sub-triangle
        if (i + j < m - 1) pts.push_back({f, (i + 2.0 / 3) / m, (j + 2.0 / 3) / m});  // inverted one
      }
  std::vector<SurfaceEval> e(pts.size());
  surface.evaluate(pts, e);
  double area = 0;
  for (const SurfaceEval& q : e) area += q.xu.cross(q.xv).norm();
  return area / (2.0 * m * m);
}

std::vector<Eigen::Vector3d> fibonacciDirections(int n) {
  std::vector<Eigen::Vector3d> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - y * y);
    d.emplace_back(r * std::cos(golden * i), y, r * std::sin(golden * i));
  }
  return d;
}

PackSphereSetup makePackSphere(const PackSphereOptions& o) {
  if (o.curves < 1) throw InputError("pack-sphere needs at least one curve");
  if (o.iterations < 0) throw InputError("the number of iterations cannot be negative");
  if (!std::isfinite(o.coverage) || o.coverage <= 0) throw InputError("coverage must be a positive number");
  if (o.vertices < 3) throw InputError("a circle needs at least 3 vertices");
  if (o.meshLevel < 0 || o.meshLevel > 5) throw InputError("mesh level must be between 0 and 5");
  if (!(o.startFraction > 0 && o.startFraction < 1)) throw InputError("start fraction must be in (0, 1)");
  PackSphereSetup set;
  set.mesh = makeIcosphere(o.meshLevel);
  set.limit = std::make_unique<LimitSurface>(set.mesh);
  set.surface = std::make_unique<LimitSurfaceEmbedding>(*set.limit);
  const LimitSurfaceEmbedding& surface = *set.surface;
  set.surfaceArea = surfaceArea(surface);

  Network net(surface.faceCount());
  NetworkParameters p;
  p.rodRadius = o.rodRadius;
  p.dMax = o.dMax;
  net.setParameters(p);

  // Target scale: N flat polygons of circumradius s_t cover `coverage` times the area.
  const std::vector<Eigen::Vector2d> polygon = regularPolygon(o.vertices);
  const double polygonArea = 0.5 * o.vertices * std::sin(2 * M_PI / o.vertices);
  set.targetScale = std::sqrt(o.coverage * set.surfaceArea / (o.curves * polygonArea));

  std::vector<SurfacePoint> centres;
  std::vector<Eigen::Vector3d> x;
  for (const Eigen::Vector3d& d : fibonacciDirections(o.curves)) {
    centres.push_back(chartPoint(set.mesh, d));
    x.push_back(set.limit->position(centres.back()));
  }
  double spacing = set.targetScale * 4;  // one curve: no neighbour, start at half the target
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) spacing = std::min(spacing, (x[i] - x[j]).norm());
  const double s0 = std::min(0.5 * set.targetScale, o.startFraction * 0.5 * spacing);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    // Orient each circle by the world's y axis (or x near the poles); circles are symmetric.
    const Eigen::Vector3d n = x[i].normalized();
    const Eigen::Vector3d ref = std::abs(n.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    EmbeddedCurve c = makeEmbeddedCurve(surface, centres[i], ref, polygon, true, s0);
    c.targetScale = set.targetScale;
    net.addCurve(c);
  }
  set.network = std::move(net);
  return set;
}

PackSphereResult packSphere(const PackSphereOptions& o, const std::function<bool(int, const StepReport&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  PackSphereSetup set = makePackSphere(o);
  PackSphereResult res;
  res.mesh = set.mesh;
  res.surfaceArea = set.surfaceArea;
  res.targetScale = set.targetScale;
  res.dMin = set.network.parameters().dMin();
  std::vector<int> all(o.curves);
  for (int i = 0; i < o.curves; ++i) all[i] = i;
  SolverSettings settings;
  settings.hessianModel = o.hessianModel;
  NetworkSolver solver(*set.surface, set.network, all, settings);
  res.dofs = solver.dofCount();
  for (int it = 0; it < o.iterations; ++it) {
    const auto t0 = std::chrono::steady_clock::now();
    const StepReport r = solver.step();
    res.secondsPerIteration.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    res.energy.push_back(solver.energy().total());
    if (r.status == StepReport::Status::Rejected) ++res.rejectedSteps;
    if (progress && !progress(it, r)) break;
  }
  res.network = solver.network();
  res.minCurveDistance = solver.minCurveDistance();
  res.intersectionCuts = solver.intersectionCuts();
  res.totalSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace cw::core
