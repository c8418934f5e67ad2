// Regular barycentric-grid tessellation of the limit surface, for display and mesh algorithms.
#include "core/surface/limit_surface_impl.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>

namespace cw::core {
namespace {

// Within base face f with s segments: "up" triangles (i,j) (i+1,j) (i,j+1) for i + j <= s - 1
// come first, row by row in j, then "down" triangles (i+1,j) (i+1,j+1) (i,j+1) for i + j <= s - 2.
int upIndex(int s, int i, int j) { return j * s - j * (j - 1) / 2 + i; }
int downIndex(int s, int i, int j) { return s * (s + 1) / 2 + j * (s - 1) - j * (j - 1) / 2 + i; }

struct GridCell {
  int i, j;
  bool up;
};

GridCell decode(int s, int local) {
  const int ups = s * (s + 1) / 2;
  const bool up = local < ups;
  int rest = up ? local : local - ups;
  const int rowLength0 = up ? s : s - 1;
  int j = 0;
  while (rest >= rowLength0 - j) rest -= rowLength0 - j++;
  return {rest, j, up};
}

}  // namespace

std::pair<int, Eigen::Vector3d> LimitTessellation::locate(const SurfacePoint& p) const {
  const int s = segments;
  const double a = p.u * s, b = p.v * s;
  const int j = std::clamp(static_cast<int>(std::floor(b)), 0, s - 1);
  const int i = std::clamp(static_cast<int>(std::floor(a)), 0, s - 1 - j);
  const double fa = a - i, fb = b - j;
  const int base = p.face * s * s;
  if (fa + fb <= 1.0) return {base + upIndex(s, i, j), Eigen::Vector3d(1.0 - fa - fb, fa, fb)};
  return {base + downIndex(s, i, j), Eigen::Vector3d(1.0 - fb, fa + fb - 1.0, 1.0 - fa)};
}

SurfacePoint LimitTessellation::pointIn(int triangle, const Eigen::Vector3d& bary) const {
  const int s = segments;
  const int face = triangle / (s * s);
  const GridCell c = decode(s, triangle % (s * s));
  const int ci[3] = {c.up ? c.i : c.i + 1, c.i + 1, c.i};
  const int cj[3] = {c.j, c.up ? c.j : c.j + 1, c.j + 1};
  double u = 0, v = 0;
  for (int k = 0; k < 3; ++k) u += bary[k] * ci[k], v += bary[k] * cj[k];
  u /= s, v /= s;
  u = std::clamp(u, 0.0, 1.0);
  v = std::clamp(v, 0.0, 1.0 - u);
  return {face, u, v};
}

std::shared_ptr<const LimitTessellation> LimitSurface::sharedTessellation(int level) const {
  if (level < 0 || level >= Impl::kTessellationLevels)
    throw InputError("tessellation level must be between 0 and 8, not " + std::to_string(level));
  const Impl& impl = *impl_;
  std::call_once(impl.tessellationOnce[static_cast<std::size_t>(level)], [&] {
    auto built = std::make_shared<const LimitTessellation>(tessellate(level));
    std::lock_guard lock(impl.tessellationMutex);
    impl.tessellations[static_cast<std::size_t>(level)] = std::move(built);
  });
  std::lock_guard lock(impl.tessellationMutex);
  return impl.tessellations[static_cast<std::size_t>(level)];
}

bool LimitSurface::hasSharedTessellation(int level) const {
  if (level < 0 || level >= Impl::kTessellationLevels) return false;
  std::lock_guard lock(impl_->tessellationMutex);
  return impl_->tessellations[static_cast<std::size_t>(level)] != nullptr;
}

LimitTessellation LimitSurface::tessellate(int level) const {
  if (level < 0 || level > 8)
    throw InputError("tessellation level must be between 0 and 8, not " + std::to_string(level));
  const Impl& impl = *impl_;
  const ControlMesh& mesh = impl.mesh;
  const int s = 1 << level, n = mesh.vertexCount(), m = mesh.faceCount();

  // One id per undirected edge, shared by the two faces along it.
  std::vector<std::array<int, 3>> edgeId(m, {-1, -1, -1});
  int edges = 0;
  for (int f = 0; f < m; ++f)
    for (int i = 0; i < 3; ++i) {
      if (edgeId[f][i] >= 0) continue;
      edgeId[f][i] = edges;
      const int g = impl.adjacency.neighbourFace[f][i];
      if (g >= 0) edgeId[g][impl.adjacency.neighbourEdge[f][i]] = edges;
      ++edges;
    }
  const int perEdge = s - 1, perFace = (s - 1) * (s - 2) / 2;
  const int total = n + edges * perEdge + m * perFace;

  // Grid point (i, j) of face f, u = i / s, v = j / s, to its shared vertex id.
  auto vertexId = [&](int f, int i, int j) {
    if (i == 0 && j == 0) return mesh.faces(f, 0);
    if (i == s && j == 0) return mesh.faces(f, 1);
    if (i == 0 && j == s) return mesh.faces(f, 2);
    int edge = -1, along = 0;  // along: steps from the edge's first corner
    if (j == 0) edge = 0, along = i;
    else if (i + j == s) edge = 1, along = j;
    else if (i == 0) edge = 2, along = s - j;
    if (edge >= 0) {
      // Number edge points from the lower-numbered end so both faces agree.
      const bool forward = mesh.faces(f, edge) < mesh.faces(f, (edge + 1) % 3);
      return n + edgeId[f][edge] * perEdge + (forward ? along : s - along) - 1;
    }
    return n + edges * perEdge + f * perFace + (j - 1) * (s - 1) - (j - 1) * j / 2 + (i - 1);
  };

  LimitTessellation t;
  t.level = level;
  t.segments = s;
  t.params.assign(total, SurfacePoint{});
  t.triangles.resize(static_cast<Eigen::Index>(m) * s * s, 3);
  for (int f = 0; f < m; ++f) {
    for (int j = 0; j <= s; ++j)
      for (int i = 0; i + j <= s; ++i) {
        SurfacePoint& param = t.params[vertexId(f, i, j)];
        if (param.face < 0) param = {f, static_cast<double>(i) / s, static_cast<double>(j) / s};
      }
    const int base = f * s * s;
    for (int j = 0; j < s; ++j)
      for (int i = 0; i + j < s; ++i) {
        t.triangles.row(base + upIndex(s, i, j)) << vertexId(f, i, j), vertexId(f, i + 1, j), vertexId(f, i, j + 1);
        if (i + j < s - 1)
          t.triangles.row(base + downIndex(s, i, j)) << vertexId(f, i + 1, j), vertexId(f, i + 1, j + 1),
              vertexId(f, i, j + 1);
      }
  }
  t.positions.resize(total, 3);
  t.normals.resize(total, 3);
  SurfaceEval e;
  for (int v = 0; v < total; ++v) {
    impl.evaluateChecked(t.params[v], e);
    t.positions.row(v) = e.x.transpose();
    t.normals.row(v) = e.normal.transpose();
  }
  return t;
}

}  // namespace cw::core
