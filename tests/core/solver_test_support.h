#pragma once
// Helpers shared by the solver tests.
#include "core/mesh/control_mesh.h"
#include "core/solver/embedding_surface.h"

#include <Eigen/Dense>
#include <optional>
#include <vector>

namespace cw::test {

/** The point of a ProjectedSphereSurface over `mesh` in direction `dir` (central projection). */
inline core::SurfacePoint sphereChartPoint(const core::ControlMesh& mesh, const Eigen::Vector3d& dir) {
  for (int f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d c0 = mesh.vertices.row(mesh.faces(f, 0)), c1 = mesh.vertices.row(mesh.faces(f, 1)),
                          c2 = mesh.vertices.row(mesh.faces(f, 2));
    Eigen::Matrix3d A;
    A << dir, -(c1 - c0), -(c2 - c0);
    const Eigen::Vector3d s = A.fullPivLu().solve(c0);  // lambda dir = c0 + u a + v b
    const double eps = 1e-12;
    if (s(0) > 0 && s(1) >= -eps && s(2) >= -eps && s(1) + s(2) <= 1 + eps)
      return {f, std::clamp(s(1), 0.0, 1.0), std::clamp(s(2), 0.0, 1.0 - std::clamp(s(1), 0.0, 1.0))};
  }
  return {-1, 0, 0};
}

/** The point of a flat control mesh (in the z = const plane) above (x, y). */
inline core::SurfacePoint planarPoint(const core::ControlMesh& mesh, double x, double y) {
  for (int f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector2d c0 = mesh.vertices.row(mesh.faces(f, 0)).head<2>(), c1 = mesh.vertices.row(mesh.faces(f, 1)).head<2>(),
                          c2 = mesh.vertices.row(mesh.faces(f, 2)).head<2>();
    Eigen::Matrix2d A;
    A << c1 - c0, c2 - c0;
    const Eigen::Vector2d s = A.inverse() * (Eigen::Vector2d(x, y) - c0);
    if (s(0) >= 0 && s(1) >= 0 && s(0) + s(1) <= 1) return {f, s(0), s(1)};
  }
  return {-1, 0, 0};
}

/** Largest distance between corresponding points after the best rigid motion (Kabsch) of `a`
 *  onto `b`. */
inline double rigidShapeError(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) ca += a[i], cb += b[i];
  ca /= double(a.size());
  cb /= double(b.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) C += (a[i] - ca) * (b[i] - cb).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (R * (a[i] - ca) + cb - b[i]).norm());
  return worst;
}

}  // namespace cw::test
