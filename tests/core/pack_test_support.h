#pragma once
// What the packing tests share: curve positions and an exact check that curves keep apart.
#include "core/mesh/mesh_import.h"
#include "core/solver/network.h"
#include "core/solver/network_queries.h"
#include "core/surface/limit_surface.h"
#include "tests/test_paths.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <cmath>
#include <vector>

namespace cw::test {

using cw::core::EmbeddedCurve;
using cw::core::LimitSurface;
using cw::core::LimitSurfaceEmbedding;
using cw::core::Network;
using Eigen::Vector3d;

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

inline std::vector<std::vector<Vector3d>> positions(const LimitSurface& surface, const Network& net) {
  const LimitSurfaceEmbedding e(surface);
  std::vector<std::vector<Vector3d>> x;
  for (const EmbeddedCurve& c : net.curves()) x.push_back(curvePositions(e, c));
  return x;
}

// Independent of the solver's distance code: exact squared distances between the edges of
// different closed curves. Counts the pairs of curves with some edge pair closer than dMin.
inline int pairsCloserThan(const std::vector<std::vector<Vector3d>>& x, double dMin) {
  auto seg = [](const Vector3d& p, const Vector3d& q) {
    return Epeck::Segment_3({p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z()});
  };
  const Epeck::FT dMin2 = Epeck::FT(dMin) * Epeck::FT(dMin);
  int close = 0;
  for (std::size_t a = 0; a < x.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) {
      bool tooClose = false;
      for (std::size_t i = 0; i < x[a].size() && !tooClose; ++i)
        for (std::size_t j = 0; j < x[b].size() && !tooClose; ++j) {
          const Vector3d &a0 = x[a][i], &a1 = x[a][(i + 1) % x[a].size()];
          const Vector3d &b0 = x[b][j], &b1 = x[b][(j + 1) % x[b].size()];
          if ((a0 - b0).norm() > 4 * dMin + (a1 - a0).norm() + (b1 - b0).norm()) continue;
          tooClose = CGAL::squared_distance(seg(a0, a1), seg(b0, b1)) < dMin2;
        }
      close += tooClose;
    }
  return close;
}

inline bool allFinite(const std::vector<std::vector<Vector3d>>& x) {
  for (const auto& c : x)
    for (const Vector3d& p : c)
      if (!p.allFinite()) return false;
  return true;
}

inline double minPairDistance(const std::vector<Vector3d>& x) {
  double d = INFINITY;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) d = std::min(d, (x[i] - x[j]).norm());
  return d;
}

/** The bundled bunny's control mesh and its limit surface, read once. */
inline const cw::core::ControlMesh& bunnyMesh() {
  static const cw::core::ControlMesh m = cw::core::importMesh(sampleFile("bunny.obj")).mesh;
  return m;
}

inline const LimitSurface& bunny() {
  static const LimitSurface s(bunnyMesh());
  return s;
}

}  // namespace cw::test
