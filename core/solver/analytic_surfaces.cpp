#include "core/solver/analytic_surfaces.h"

#include "core/util/input_error.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace cw::core {
namespace {

// Corner c of the reference triangle in (u, v).
Eigen::Vector2d corner(int c) { return c == 0 ? Eigen::Vector2d(0, 0) : c == 1 ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1); }

}  // namespace

MeshChartSurface::MeshChartSurface(const ControlMesh& mesh) : mesh_(mesh), adjacency_(computeFaceAdjacency(mesh)) {
  if (mesh.empty()) throw InputError("a surface needs at least one face");
  const Eigen::Vector3d lo = mesh.vertices.colwise().minCoeff(), hi = mesh.vertices.colwise().maxCoeff();
  scale_ = (hi - lo).norm();
}

Eigen::Vector3d MeshChartSurface::flatPoint(const SurfacePoint& p) const {
  const auto f = mesh_.faces.row(p.face);
  const Eigen::Vector3d c0 = mesh_.vertices.row(f(0)), c1 = mesh_.vertices.row(f(1)), c2 = mesh_.vertices.row(f(2));
  return c0 + p.u * (c1 - c0) + p.v * (c2 - c0);
}

void MeshChartSurface::evaluate(std::span<const SurfacePoint> points, std::span<SurfaceEval> out) const {
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = evaluate(points[i]);
}

TraceResult MeshChartSurface::trace(const SurfacePoint& start, const Eigen::Vector2d& dp) const {
  TraceResult r;
  SurfacePoint p = start;
  Eigen::Vector2d d = dp;  // the step still to travel, in p.face's frame
  for (int crossings = 0; crossings < 10000; ++crossings) {
    // Largest tau in [0, 1] keeping p + tau d inside: v >= 0 (edge 0), u + v <= 1 (edge 1), u >= 0 (edge 2).
    double tau = 1.0;
    int exitEdge = -1;
    if (d.y() < 0 && -p.v / d.y() < tau) tau = -p.v / d.y(), exitEdge = 0;
    if (d.x() + d.y() > 0 && (1 - p.u - p.v) / (d.x() + d.y()) < tau) tau = (1 - p.u - p.v) / (d.x() + d.y()), exitEdge = 1;
    if (d.x() < 0 && -p.u / d.x() < tau) tau = -p.u / d.x(), exitEdge = 2;
    tau = std::max(tau, 0.0);
    if (exitEdge < 0) {
      p.u += d.x();
      p.v += d.y();
      r.point = p;
      r.direction = d;
      r.status = TraceStatus::Completed;
      return r;
    }
    Eigen::Vector2d q(p.u + tau * d.x(), p.v + tau * d.y());
    // Snap onto the exit edge and read the position along it (from corner e to corner e + 1).
    double lambda;
    if (exitEdge == 0) q.y() = 0, lambda = q.x();
    else if (exitEdge == 1) q.x() = 1 - q.y(), lambda = q.y();
    else q.x() = 0, lambda = 1 - q.y();
    lambda = std::clamp(lambda, 0.0, 1.0);
    const Eigen::Vector2d rest = (1 - tau) * d;
    const SurfacePoint onEdge{p.face, q.x(), q.y()};
    const int nf = adjacency_.neighbourFace[p.face][exitEdge];
    if (nf < 0) {
      r.point = onEdge;
      r.direction = rest;
      r.remaining = dp.norm() > 0 ? rest.norm() / std::max(dp.norm(), 1e-300) : 0.0;
      r.status = TraceStatus::Boundary;
      return r;
    }
    const int ne = adjacency_.neighbourEdge[p.face][exitEdge];
    // The shared edge runs the other way in the neighbour.
    const Eigen::Vector2d nq = corner(ne) + (1 - lambda) * (corner((ne + 1) % 3) - corner(ne));
    const SurfacePoint next{nf, std::clamp(nq.x(), 0.0, 1.0), std::clamp(nq.y(), 0.0, 1.0)};
    // Carry the step over: J_k d_k = J_l d_l in the least-squares sense.
    const SurfaceEval ek = evaluate(onEdge), el = evaluate(next);
    Eigen::Matrix<double, 3, 2> Jk, Jl;
    Jk << ek.xu, ek.xv;
    Jl << el.xu, el.xv;
    d = Jl.householderQr().solve(Jk * rest);
    p = next;
    ++r.edgeCrossings;
  }
  r.point = p;
  r.status = TraceStatus::Stalled;
  return r;
}

PlanarMeshSurface::PlanarMeshSurface(const ControlMesh& mesh) : MeshChartSurface(mesh) {
  // Plane through vertex 0 with the normal of face 0; every vertex must lie on it.
  const auto f = mesh.faces.row(0);
  const Eigen::Vector3d c0 = mesh.vertices.row(f(0));
  const Eigen::Vector3d n = (Eigen::Vector3d(mesh.vertices.row(f(1))) - c0)
                                .cross(Eigen::Vector3d(mesh.vertices.row(f(2))) - c0)
                                .normalized();
  for (int i = 0; i < mesh.vertexCount(); ++i)
    if (std::abs((Eigen::Vector3d(mesh.vertices.row(i)) - c0).dot(n)) > 1e-12 * scale_)
      throw InputError("planar surface: control vertex " + std::to_string(i) + " is off the plane");
}

SurfaceEval PlanarMeshSurface::evaluate(const SurfacePoint& p) const {
  const auto f = mesh_.faces.row(p.face);
  const Eigen::Vector3d c0 = mesh_.vertices.row(f(0)), c1 = mesh_.vertices.row(f(1)), c2 = mesh_.vertices.row(f(2));
  SurfaceEval e;
  e.x = c0 + p.u * (c1 - c0) + p.v * (c2 - c0);
  e.xu = c1 - c0;
  e.xv = c2 - c0;
  e.xuu = e.xuv = e.xvv = Eigen::Vector3d::Zero();
  e.normal = e.xu.cross(e.xv).normalized();
  return e;
}

ProjectedSphereSurface::ProjectedSphereSurface(const ControlMesh& mesh, double radius)
    : MeshChartSurface(mesh), radius_(radius) {
  if (!std::isfinite(radius) || radius <= 0) throw InputError("sphere radius must be positive");
  for (int i = 0; i < mesh.faceCount(); ++i) {
    const auto f = mesh.faces.row(i);
    const Eigen::Vector3d c0 = mesh.vertices.row(f(0)), c1 = mesh.vertices.row(f(1)), c2 = mesh.vertices.row(f(2));
    if ((c1 - c0).cross(c2 - c0).dot(c0) <= 0)
      throw InputError("projected sphere: face " + std::to_string(i) + " is not seen counter-clockwise from the origin");
  }
  scale_ = 2.0 * std::sqrt(3.0) * radius;
}

SurfaceEval ProjectedSphereSurface::evaluate(const SurfacePoint& p) const {
  const auto f = mesh_.faces.row(p.face);
  const Eigen::Vector3d c0 = mesh_.vertices.row(f(0)), c1 = mesh_.vertices.row(f(1)), c2 = mesh_.vertices.row(f(2));
  const Eigen::Vector3d a = c1 - c0, b = c2 - c0;
  const Eigen::Vector3d y = c0 + p.u * a + p.v * b;
  const double rho = y.norm(), r3 = rho * rho * rho, r5 = r3 * rho * rho;
  // x = R y / |y|; D x[a] = R (a / rho - y (y.a) / rho^3);
  // D2 x[a, b] = R (-a (y.b) - b (y.a) - y (a.b)) / rho^3 + 3 R y (y.a)(y.b) / rho^5.
  auto first = [&](const Eigen::Vector3d& w) { return radius_ * (w / rho - y * y.dot(w) / r3); };
  auto second = [&](const Eigen::Vector3d& w, const Eigen::Vector3d& z) {
    return radius_ * ((-w * y.dot(z) - z * y.dot(w) - y * w.dot(z)) / r3 + 3.0 * y * y.dot(w) * y.dot(z) / r5);
  };
  SurfaceEval e;
  e.x = radius_ * y / rho;
  e.xu = first(a);
  e.xv = first(b);
  e.xuu = second(a, a);
  e.xuv = second(a, b);
  e.xvv = second(b, b);
  e.normal = e.xu.cross(e.xv).normalized();
  return e;
}

}  // namespace cw::core
