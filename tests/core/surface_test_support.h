#pragma once
// Shared fixtures of the limit-surface tests: the four test meshes, sample points (random ones
// and ones crowding irregular vertices), Loop's closed-form vertex limit masks, and OpenMesh
// Loop refinement with the surface point of every refined vertex.
#include "core/mesh/control_mesh.h"
#include "core/mesh/loop_refine.h"
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_topology.h"
#include "core/mesh/sample_meshes.h"
#include "core/surface/limit_surface.h"
#include "tests/test_paths.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace cw::test {

struct NamedMesh {
  std::string name;
  core::ControlMesh mesh;
};

inline const core::ControlMesh& bunny() {
  static const core::ControlMesh m = core::importMesh(sampleFile("bunny.obj")).mesh;
  return m;
}

/** Bunny (valences 3..10), icosphere (valences 5, 6), torus (all 6), open disk (boundary). */
inline std::vector<NamedMesh> testMeshes() {
  return {{"bunny", bunny()},
          {"icosphere", core::makeIcosphere(1)},
          {"torus", core::makeTorus(1.0, 0.35, 16, 8)},
          {"disk", core::makeDiskPatch(4, 0.3)}};
}

inline core::ControlMesh translated(core::ControlMesh m, const Eigen::Vector3d& t) {
  m.vertices.rowwise() += t.transpose();
  return m;
}

/** Sorted one-ring neighbours of every vertex, and whether it is on the boundary. */
struct OneRings {
  std::vector<std::vector<int>> ring;  // in fan order (counter-clockwise), starting at a boundary if any
  std::vector<bool> boundary;
};

inline OneRings oneRings(const core::ControlMesh& m) {
  const int n = m.vertexCount();
  // next[v][a] = b when some face has corners v, a, b in counter-clockwise order.
  std::vector<std::vector<std::pair<int, int>>> fan(n);
  for (int f = 0; f < m.faceCount(); ++f)
    for (int i = 0; i < 3; ++i) fan[m.faces(f, i)].push_back({m.faces(f, (i + 1) % 3), m.faces(f, (i + 2) % 3)});
  OneRings r;
  r.ring.resize(n);
  r.boundary.assign(n, false);
  for (int v = 0; v < n; ++v) {
    std::set<int> heads, tails;
    for (auto [a, b] : fan[v]) heads.insert(a), tails.insert(b);
    int start = fan[v].front().first;
    for (auto [a, b] : fan[v])
      if (!tails.count(a)) start = a, r.boundary[v] = true;
    int cur = start;
    for (std::size_t k = 0; k <= fan[v].size(); ++k) {
      r.ring[v].push_back(cur);
      int next = -1;
      for (auto [a, b] : fan[v])
        if (a == cur) next = b;
      if (next < 0 || next == start) break;
      cur = next;
    }
  }
  return r;
}

/** Loop's closed-form limit position of vertex v (interior: Loop 1987 / Hoppe et al. 1994
 *  mask with Loop's original weights; boundary: the cubic B-spline mask 1/6, 2/3, 1/6). */
inline Eigen::Vector3d loopLimitPosition(const core::ControlMesh& m, const OneRings& r, int v) {
  const auto P = [&](int i) { return Eigen::Vector3d(m.vertices.row(i).transpose()); };
  const auto& ring = r.ring[v];
  if (r.boundary[v]) return (P(ring.front()) + 4.0 * P(v) + P(ring.back())) / 6.0;
  const double n = static_cast<double>(ring.size());
  const double c = 3.0 / 8.0 + std::cos(2.0 * M_PI / n) / 4.0;
  const double beta = (5.0 / 8.0 - c * c) / n;
  const double chi = 1.0 / (3.0 / (8.0 * beta) + n);
  Eigen::Vector3d x = (1.0 - n * chi) * P(v);
  for (int w : ring) x += chi * P(w);
  return x;
}

/** Loop's limit tangent masks at an interior vertex: the normal they span (outward). */
inline Eigen::Vector3d loopLimitNormal(const core::ControlMesh& m, const OneRings& r, int v) {
  const auto& ring = r.ring[v];
  const double n = static_cast<double>(ring.size());
  Eigen::Vector3d t1 = Eigen::Vector3d::Zero(), t2 = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Eigen::Vector3d p = m.vertices.row(ring[k]).transpose();
    t1 += std::cos(2.0 * M_PI * k / n) * p;
    t2 += std::sin(2.0 * M_PI * k / n) * p;
  }
  return t1.cross(t2).normalized();
}

/** The vertices whose valence is not the regular one (6 inside, 4 on a boundary). */
inline std::vector<int> irregularVertices(const core::ControlMesh& m) {
  const OneRings r = oneRings(m);
  std::vector<int> out;
  for (int v = 0; v < m.vertexCount(); ++v) {
    const int valence = static_cast<int>(r.ring[v].size());
    if (valence != (r.boundary[v] ? 4 : 6)) out.push_back(v);
  }
  return out;
}

inline Eigen::Matrix<double, 3, 2> jacobianOf(const core::SurfaceEval& e) {
  Eigen::Matrix<double, 3, 2> j;
  j << e.xu, e.xv;
  return j;
}

/** A surface point at a vertex's corner of face f. */
inline core::SurfacePoint cornerPoint(int f, int corner) {
  return {f, corner == 1 ? 1.0 : 0.0, corner == 2 ? 1.0 : 0.0};
}

/** The point with barycentric weights (a, b, c) relative to corners (corner, corner+1, corner+2). */
inline core::SurfacePoint nearCorner(int f, int corner, double a, double b, double c) {
  double w[3];
  w[corner] = a, w[(corner + 1) % 3] = b, w[(corner + 2) % 3] = c;
  return {f, w[1], w[2]};
}

/** Points of faces around irregular vertices: centroids of the sub-triangles of every depth
 *  that the adaptive refinement makes there, the rotated middle ones included. */
inline std::vector<core::SurfacePoint> pointsNearIrregularVertices(const core::ControlMesh& m, int maxVertices,
                                                                   int maxDepth = 8) {
  std::vector<core::SurfacePoint> out;
  const std::vector<int> irregular = irregularVertices(m);
  const int step = std::max(1, static_cast<int>(irregular.size()) / std::max(maxVertices, 1));
  for (std::size_t k = 0; k < irregular.size(); k += step) {
    const int v = irregular[k];
    for (int f = 0; f < m.faceCount(); ++f)
      for (int c = 0; c < 3; ++c) {
        if (m.faces(f, c) != v) continue;
        for (int d = 1; d <= maxDepth; ++d) {
          const double h = std::ldexp(1.0, -d);  // legs of the depth-d sub-triangles
          out.push_back(nearCorner(f, c, 1.0 - 4.0 / 3.0 * h, 2.0 / 3.0 * h, 2.0 / 3.0 * h));  // rotated middle
          out.push_back(nearCorner(f, c, 1.0 - 5.0 / 3.0 * h, 4.0 / 3.0 * h, 1.0 / 3.0 * h));  // beside it
        }
      }
  }
  return out;
}

inline std::vector<core::SurfacePoint> randomPoints(const core::ControlMesh& m, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> face(0, m.faceCount() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<core::SurfacePoint> out;
  for (int i = 0; i < count; ++i) {
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    out.push_back({face(rng), u, v});
  }
  return out;
}

/** OpenMesh Loop refinement with, for every refined vertex, the surface point it converges
 *  to: vertex positions of the old mesh keep their indices, each new vertex splits an edge
 *  whose ends are its only old neighbours, and its parameter is their midpoint. */
struct TrackedRefinement {
  core::ControlMesh mesh;
  std::vector<core::SurfacePoint> params;
};

inline std::vector<TrackedRefinement> refineTracked(const core::LimitSurface& surface, int levels) {
  const core::ControlMesh& base = surface.controlMesh();
  std::vector<std::vector<int>> vertexFaces(base.vertexCount());
  for (int f = 0; f < base.faceCount(); ++f)
    for (int c = 0; c < 3; ++c) vertexFaces[base.faces(f, c)].push_back(f);
  // Faces a surface point can be written in: its own, across an edge, or around a vertex.
  const auto candidates = [&](const core::SurfacePoint& p) {
    std::vector<int> out;
    const double b[3] = {1 - p.u - p.v, p.u, p.v};
    for (int c = 0; c < 3; ++c)
      if (b[c] == 1.0) return vertexFaces[base.faces(p.face, c)];
    out.push_back(p.face);
    for (int c = 0; c < 3; ++c)
      if (b[c] == 0.0 && surface.adjacency().neighbourFace[p.face][(c + 1) % 3] >= 0)
        out.push_back(surface.adjacency().neighbourFace[p.face][(c + 1) % 3]);
    return out;
  };
  TrackedRefinement cur{base, {}};
  cur.params.resize(base.vertexCount());
  for (int f = base.faceCount() - 1; f >= 0; --f)
    for (int c = 0; c < 3; ++c) cur.params[base.faces(f, c)] = cornerPoint(f, c);
  std::vector<TrackedRefinement> levelsOut;
  for (int l = 1; l <= levels; ++l) {
    TrackedRefinement next{core::loopRefine(cur.mesh, 1), cur.params};
    const int oldCount = cur.mesh.vertexCount();
    std::vector<std::vector<int>> oldNeighbours(next.mesh.vertexCount() - oldCount);
    for (int f = 0; f < next.mesh.faceCount(); ++f)
      for (int i = 0; i < 3; ++i) {
        const int a = next.mesh.faces(f, i), b = next.mesh.faces(f, (i + 1) % 3);
        if (a >= oldCount && b < oldCount) oldNeighbours[a - oldCount].push_back(b);
        if (b >= oldCount && a < oldCount) oldNeighbours[b - oldCount].push_back(a);
      }
    next.params.resize(next.mesh.vertexCount());
    for (std::size_t k = 0; k < oldNeighbours.size(); ++k) {
      std::set<int> ends(oldNeighbours[k].begin(), oldNeighbours[k].end());
      if (ends.size() != 2) throw std::runtime_error("refined vertex is not an edge split");
      const core::SurfacePoint pa = cur.params[*ends.begin()], pb = cur.params[*ends.rbegin()];
      const std::vector<int> ca = candidates(pa), cb = candidates(pb);
      bool done = false;
      for (int f : ca) {
        if (done || std::find(cb.begin(), cb.end(), f) == cb.end()) continue;
        const auto qa = surface.expressInFace(pa, f), qb = surface.expressInFace(pb, f);
        if (!qa || !qb) continue;
        next.params[oldCount + k] = {f, 0.5 * (qa->u + qb->u), 0.5 * (qa->v + qb->v)};
        done = true;
      }
      if (!done) throw std::runtime_error("edge ends share no base face");
    }
    levelsOut.push_back(next);
    cur = std::move(next);
  }
  return levelsOut;
}

}  // namespace cw::test
