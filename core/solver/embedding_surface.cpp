#include "core/solver/embedding_surface.h"

#include <Eigen/Geometry>

namespace cw::core {

VertexFrame makeVertexFrame(const SurfaceEval& e) {
  VertexFrame f;
  f.x = e.x;
  f.J.col(0) = e.xu;
  f.J.col(1) = e.xv;
  f.xuu = e.xuu;
  f.xuv = e.xuv;
  f.xvv = e.xvv;
  const Eigen::Vector3d m = e.xu.cross(e.xv);
  const double len = m.norm();
  if (!(len > 0)) return f;  // degenerate parameterisation: the caller sees N = 0
  f.n = m / len;
  const Eigen::Vector3d mu = e.xuu.cross(e.xv) + e.xu.cross(e.xuv);
  const Eigen::Vector3d mv = e.xuv.cross(e.xv) + e.xu.cross(e.xvv);
  const Eigen::Matrix3d P = (Eigen::Matrix3d::Identity() - f.n * f.n.transpose()) / len;
  f.N.col(0) = P * mu;
  f.N.col(1) = P * mv;
  return f;
}

}  // namespace cw::core
