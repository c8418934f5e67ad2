#include "core/analogy/slice_deformation.h"

#include "core/solver/work_pool.h"
#include "core/util/input_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <queue>

namespace cw::core {
namespace {

/** The mesh's vertex neighbours, compressed: neighbours of v are at [start[v], start[v + 1]). */
struct Neighbours {
  std::vector<int> start, of;
};

Neighbours neighboursOf(const ControlMesh& mesh) {
  std::vector<std::vector<int>> lists(static_cast<std::size_t>(mesh.vertexCount()));
  for (int f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      lists[static_cast<std::size_t>(a)].push_back(b);
      lists[static_cast<std::size_t>(b)].push_back(a);
    }
  Neighbours n;
  n.start.push_back(0);
  for (std::vector<int>& l : lists) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
    n.of.insert(n.of.end(), l.begin(), l.end());
    n.start.push_back(static_cast<int>(n.of.size()));
  }
  return n;
}

Eigen::Vector3d perpendicularTo(const Eigen::Vector3d& n) {
  const Eigen::Vector3d other = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(other).normalized();
}

/** `t` carried from the tangent plane of `from` to that of `to` by the rotation between them. */
Eigen::Vector3d transported(const Eigen::Vector3d& t, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Eigen::Vector3d r = Eigen::Quaterniond::FromTwoVectors(from, to) * t;
  r -= r.dot(to) * to;
  return r.norm() > 0 ? Eigen::Vector3d(r.normalized()) : perpendicularTo(to);
}

/** A vertex a slice moves: its weight w_c and w_c^2 M_v^T M_u (u' - u). */
struct Contribution {
  int vertex;
  double weight;
  Eigen::Vector3d move;
};

struct Mesh {
  const ControlMesh& mesh;
  const Neighbours& neighbours;
  const std::vector<Eigen::Vector3d>& normals;
  const std::vector<char>& inRegion;
};

/** The frame of a slice sample: the curve tangent and the surface normal. */
struct Frame {
  Eigen::Vector3d t, n;
  Eigen::Vector3d local(const Eigen::Vector3d& d) const { return {t.dot(d), n.cross(t).dot(d), n.dot(d)}; }
  Eigen::Vector3d global(const Eigen::Vector3d& l) const { return l.x() * t + l.y() * n.cross(t) + l.z() * n; }
};

/** The closest point u on a slice to a point near it, with what the slice asks there (the
 *  displacement and the frame, interpolated between the samples). */
struct Foot {
  Frame frame;
  Eigen::Vector3d delta;
  double distance;
};

/** Frames at the samples of one slice. */
struct SliceFrames {
  const Slice& slice;
  const SliceDisplacement& move;
  std::vector<Frame> frames;

  /** u on the segments either side of sample k, closest to x. */
  Foot footNear(std::size_t k, const Eigen::Vector3d& x) const {
    const std::size_t m = slice.samples.size();
    Foot best{frames[k], move.displacement[k], (x - slice.samples[k].position).norm()};
    for (const std::size_t other : {k == 0 ? (slice.closed ? m - 1 : k) : k - 1, k + 1 == m ? (slice.closed ? 0 : k) : k + 1}) {
      if (other == k) continue;
      const Eigen::Vector3d p = slice.samples[k].position, d = slice.samples[other].position - p;
      if (d.squaredNorm() == 0) continue;
      const double f = std::clamp((x - p).dot(d) / d.squaredNorm(), 0.0, 1.0), dist = (p + f * d - x).norm();
      if (dist >= best.distance) continue;
      Eigen::Vector3d n = (1 - f) * frames[k].n + f * frames[other].n;
      n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : frames[k].n;
      Eigen::Vector3d t = (1 - f) * frames[k].t + f * frames[other].t;
      t -= t.dot(n) * n;
      best = {{t.norm() > 0 ? Eigen::Vector3d(t.normalized()) : perpendicularTo(n), n},
              (1 - f) * move.displacement[k] + f * move.displacement[other], dist};
    }
    return best;
  }
};

/** Shortest paths along the edges from every sample of one slice, out to 3 r_c, with the
 *  tangent carried along; the vertices reached in the region and what the slice asks of them.
 *  A vertex next to the slice takes the closest point u on it (not just the nearest sample, so
 *  the displacement varies smoothly from vertex to vertex); the vertices beyond take u from
 *  the one their path passes. */
std::vector<Contribution> influenceOf(const Mesh& m, const Slice& slice, const SliceDisplacement& move) {
  const std::size_t n = static_cast<std::size_t>(m.mesh.vertexCount());
  const double reach = kInfluenceRadii * move.radius;
  SliceFrames sf{slice, move, {}};
  for (std::size_t k = 0; k < slice.samples.size(); ++k) {
    const Eigen::Vector3d normal = sampleNormal(m.normals, slice.samples[k]);
    sf.frames.push_back({sampleTangent(slice, k, normal), normal});
  }
  std::vector<Foot> feet;
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> foot(n, -1), parent(n, -1);
  std::vector<char> settled(n, 0);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  const auto offer = [&](int v, double d, int f, int from) {
    if (d > reach || d >= dist[static_cast<std::size_t>(v)]) return;
    dist[static_cast<std::size_t>(v)] = d;
    foot[static_cast<std::size_t>(v)] = f;
    parent[static_cast<std::size_t>(v)] = from;
    heap.emplace(d, v);
  };
  for (std::size_t k = 0; k < slice.samples.size(); ++k)
    for (int v : {slice.samples[k].a, slice.samples[k].b}) {
      feet.push_back(sf.footNear(k, m.mesh.vertices.row(v).transpose()));
      offer(v, feet.back().distance, static_cast<int>(feet.size() - 1), -1);
    }
  std::vector<Eigen::Vector3d> tangent(n, Eigen::Vector3d::Zero());
  std::vector<Contribution> out;
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    const std::size_t vi = static_cast<std::size_t>(v);
    if (settled[vi] || d != dist[vi]) continue;
    settled[vi] = 1;
    const Foot& u = feet[static_cast<std::size_t>(foot[vi])];
    const int p = parent[vi];
    tangent[vi] = p < 0 ? transported(u.frame.t, u.frame.n, m.normals[vi])
                        : transported(tangent[static_cast<std::size_t>(p)], m.normals[static_cast<std::size_t>(p)], m.normals[vi]);
    if (m.inRegion.empty() || m.inRegion[vi]) {
      const double w = std::exp(-0.5 * (d / move.radius) * (d / move.radius));
      const Frame at{tangent[vi], m.normals[vi]};
      out.push_back({v, w, w * w * at.global(u.frame.local(u.delta))});
    }
    for (int i = m.neighbours.start[vi]; i < m.neighbours.start[vi + 1]; ++i) {
      const int q = m.neighbours.of[static_cast<std::size_t>(i)];
      if (!settled[static_cast<std::size_t>(q)])
        offer(q, d + (m.mesh.vertices.row(q) - m.mesh.vertices.row(v)).norm(), foot[vi], v);
    }
  }
  return out;
}

void checkInput(const ControlMesh& mesh, const std::vector<Slice>& slices, const std::vector<SliceDisplacement>& moves,
                const std::vector<char>& inRegion) {
  if (moves.size() != slices.size())
    throw InputError("one displacement list per slice is needed (" + std::to_string(moves.size()) + " for " +
                     std::to_string(slices.size()) + " slices)");
  if (!inRegion.empty() && inRegion.size() != static_cast<std::size_t>(mesh.vertexCount()))
    throw InputError("the region must have one flag per vertex");
  for (std::size_t c = 0; c < slices.size(); ++c) {
    if (!(moves[c].radius > 0) || !std::isfinite(moves[c].radius))
      throw InputError("the radius of influence of slice " + std::to_string(c) + " must be a positive number");
    if (moves[c].displacement.size() != slices[c].samples.size())
      throw InputError("slice " + std::to_string(c) + " needs one displacement per sample");
    for (const Eigen::Vector3d& d : moves[c].displacement)
      if (!d.allFinite()) throw InputError("slice " + std::to_string(c) + " has a displacement that is not finite");
  }
}

}  // namespace

Eigen::Vector3d sampleNormal(const std::vector<Eigen::Vector3d>& normals, const SliceSample& s) {
  const Eigen::Vector3d n = (1 - s.t) * normals[static_cast<std::size_t>(s.a)] + s.t * normals[static_cast<std::size_t>(s.b)];
  return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d sampleTangent(const Slice& slice, std::size_t k, const Eigen::Vector3d& normal) {
  const std::size_t m = slice.samples.size();
  std::size_t before = k == 0 ? (slice.closed ? m - 1 : 0) : k - 1;
  std::size_t after = k + 1 == m ? (slice.closed ? 0 : k) : k + 1;
  Eigen::Vector3d t = slice.samples[after].position - slice.samples[before].position;
  t -= t.dot(normal) * normal;
  return t.norm() > 0 ? Eigen::Vector3d(t.normalized()) : perpendicularTo(normal);
}

VertexMatrix deformBySlices(const ControlMesh& mesh, const std::vector<Slice>& slices,
                            const std::vector<SliceDisplacement>& moves, const std::vector<char>& inRegion, int threads,
                            DeformationReport* report) {
  checkInput(mesh, slices, moves, inRegion);
  const Neighbours neighbours = neighboursOf(mesh);
  const std::vector<Eigen::Vector3d> normals = vertexNormals(mesh);
  const Mesh m{mesh, neighbours, normals, inRegion};
  // Each slice on its own (any thread), then summed in slice order: the same for any count.
  std::vector<std::vector<Contribution>> perSlice(slices.size());
  WorkPool pool(std::max(1, threads));
  pool.run(static_cast<int>(slices.size()), [&](int c) {
    perSlice[static_cast<std::size_t>(c)] = influenceOf(m, slices[static_cast<std::size_t>(c)], moves[static_cast<std::size_t>(c)]);
  });
  std::vector<double> weight(static_cast<std::size_t>(mesh.vertexCount()), 0.0);
  std::vector<Eigen::Vector3d> move(weight.size(), Eigen::Vector3d::Zero());
  for (const std::vector<Contribution>& list : perSlice)
    for (const Contribution& c : list) {
      weight[static_cast<std::size_t>(c.vertex)] += c.weight;
      move[static_cast<std::size_t>(c.vertex)] += c.move;
    }
  VertexMatrix out = mesh.vertices;
  DeformationReport r;
  for (std::size_t v = 0; v < weight.size(); ++v) {
    if (weight[v] <= 0) continue;
    // v' = sum w v_c / sum w = v + sum w^2 M (u' - u) / sum w: written so, v stays v exactly when nothing moves.
    const Eigen::Vector3d d = move[v] / weight[v];
    out.row(static_cast<Eigen::Index>(v)) += d.transpose();
    if (d.norm() > 0) ++r.moved;
    r.largestMove = std::max(r.largestMove, d.norm());
  }
  if (report) *report = r;
  return out;
}

}  // namespace cw::core
