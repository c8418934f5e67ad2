#include "core/solver/embedding_surface.h"

namespace cw::core {

int LimitSurfaceEmbedding::faceCount() const { return surface_.faceCount(); }
double LimitSurfaceEmbedding::scale() const { return surface_.scale(); }

void LimitSurfaceEmbedding::evaluate(std::span<const SurfacePoint> points, std::span<SurfaceEval> out) const {
  surface_.evaluate(points, out);
}

TraceResult LimitSurfaceEmbedding::trace(const SurfacePoint& p, const Eigen::Vector2d& dp) const {
  return surface_.trace(p, dp);
}

}  // namespace cw::core
