// Moving surface points across triangles (seed paper, section 3.5).
#include "core/surface/limit_surface_impl.h"

#include "core/util/input_error.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::core {
namespace {

// A barycentric coordinate this small counts as zero when deciding whether a point lies on an
// edge or a vertex (the same slack checkedPoint allows for rounding).
constexpr double kOnEdge = 1e-12;
// A direction whose outward rate is below this fraction of its size still runs along the edge.
constexpr double kGrazing = 1e-9;

using Bary = std::array<double, 3>;

Bary barycentric(const SurfacePoint& p) { return {1.0 - p.u - p.v, p.u, p.v}; }
/** Rates of change of the three barycentric coordinates for a parametric velocity d. */
Bary rates(const Eigen::Vector2d& d) { return {-(d.x() + d.y()), d.x(), d.y()}; }

/** The point with barycentric coordinates b (clamped to >= 0 and normalised). A coordinate
 *  that is zero stays exactly zero in 1 - u - v, u or v, so points on edges are on them. */
SurfacePoint fromBary(int face, Bary b) {
  for (double& c : b) c = std::max(c, 0.0);
  const double sum = b[0] + b[1] + b[2];
  SurfacePoint p{face, b[1] / sum, b[2] / sum};
  if (b[0] == 0.0) p.v = 1.0 - p.u;
  return p;
}

SurfacePoint cornerPoint(int face, int corner) { return {face, corner == 1 ? 1.0 : 0.0, corner == 2 ? 1.0 : 0.0}; }

int localCorner(const ControlMesh& mesh, int face, int vertex) {
  for (int i = 0; i < 3; ++i)
    if (mesh.faces(face, i) == vertex) return i;
  return -1;
}

/** Removes the part of d that would make barycentric coordinate c decrease (used when a
 *  direction carried onto an edge or vertex points outward by rounding only). */
Eigen::Vector2d keepCoordinate(Eigen::Vector2d d, int c) {
  // Parametric directions along which coordinate c stays constant.
  static const Eigen::Vector2d along[3] = {Eigen::Vector2d(1, -1).normalized(), {0, 1}, {1, 0}};
  if (rates(d)[c] < 0) d = along[c] * along[c].dot(d);
  return d;
}

Eigen::Vector2d leastSquares(const Eigen::Matrix<double, 3, 2>& j, const Eigen::Vector3d& rhs) {
  // Householder QR of the 3 x 2 Jacobian: the least-squares solution the paper gets from the
  // normal equations, without squaring the condition number.
  return j.householderQr().solve(rhs);
}

}  // namespace

std::optional<SurfacePoint> LimitSurface::expressInFace(const SurfacePoint& point, int face) const {
  const SurfacePoint p = checkedPoint(point);
  if (face < 0 || face >= faceCount())
    throw InputError("face " + std::to_string(face) + " is out of range (the mesh has " +
                     std::to_string(faceCount()) + " faces)");
  if (face == p.face) return p;
  const ControlMesh& mesh = impl_->mesh;
  const Bary b = barycentric(p);
  Bary out{0, 0, 0};
  int placed = 0, support = 0;
  for (int c = 0; c < 3; ++c) {
    if (b[c] <= kOnEdge) continue;
    ++support;
    const int corner = localCorner(mesh, face, mesh.faces(p.face, c));
    if (corner < 0) return std::nullopt;
    out[corner] = b[c];
    ++placed;
  }
  if (support == 3 || placed != support) return std::nullopt;
  return fromBary(face, out);
}

TraceResult LimitSurface::trace(const SurfacePoint& start, const Eigen::Vector2d& dp,
                                const TraceOptions& options) const {
  if (!dp.allFinite()) throw InputError("trace: the step has a non-finite component");
  const Impl& s = *impl_;
  const ControlMesh& mesh = s.mesh;
  SurfacePoint p = checkedPoint(start);
  Eigen::Vector2d d = dp;  // velocity in p.face's frame: the whole step takes unit time
  double remaining = 1.0;
  TraceResult r;
  if (options.recordPath) r.path.push_back(p);
  SurfaceEval e;

  auto jacobianAt = [&](const SurfacePoint& q) {
    s.evaluateChecked(q, e);
    return jacobian(e);
  };

  while (true) {
    if (r.edgeCrossings + r.vertexCrossings > options.maxCrossings) {
      r.status = TraceStatus::Stalled;
      break;
    }
    const Bary b = barycentric(p);
    const Bary rate = rates(remaining * d);
    double tExit = 1.0;
    int hit = -1;  // barycentric coordinate that reaches zero first
    for (int c = 0; c < 3; ++c)
      if (rate[c] < 0 && b[c] < -rate[c] * tExit) {
        tExit = std::max(b[c], 0.0) / -rate[c];
        hit = c;
      }
    if (hit < 0) {  // the rest of the step stays in this triangle
      const Eigen::Vector2d step = remaining * d;
      p.u = std::clamp(p.u + step.x(), 0.0, 1.0);
      p.v = std::clamp(p.v + step.y(), 0.0, 1.0 - p.u);
      remaining = 0.0;
      r.status = TraceStatus::Completed;
      break;
    }
    Bary nb{b[0] + tExit * rate[0], b[1] + tExit * rate[1], b[2] + tExit * rate[2]};
    nb[hit] = 0.0;
    const SurfacePoint exitPoint = fromBary(p.face, nb);
    remaining *= 1.0 - tExit;
    const Bary eb = barycentric(exitPoint);
    int zeros = 0, corner = -1;
    for (int c = 0; c < 3; ++c) {
      if (eb[c] <= kOnEdge) ++zeros;
      else corner = c;
    }

    if (zeros < 2) {
      // Through the edge opposite corner `hit`: local edge e runs from corner e to e + 1.
      const int edge = (hit + 1) % 3;
      const int next = s.adjacency.neighbourFace[p.face][edge];
      if (next < 0) {
        p = exitPoint;
        r.status = TraceStatus::Boundary;
        break;
      }
      const int nextEdge = s.adjacency.neighbourEdge[p.face][edge];
      // The neighbour runs along the edge the other way: its corner nextEdge + 1 is our e.
      const double t = eb[(edge + 1) % 3];
      Bary lb{0, 0, 0};
      lb[nextEdge] = t;
      lb[(nextEdge + 1) % 3] = 1.0 - t;
      const SurfacePoint entry = fromBary(next, lb);
      const Eigen::Vector3d world = jacobianAt(exitPoint) * d;
      d = leastSquares(jacobianAt(entry), world);
      // Coordinate opposite the entry edge must not decrease, or rounding bounces us back.
      const int opposite = (nextEdge + 2) % 3;
      if (rates(d)[opposite] < 0 && -rates(d)[opposite] <= kGrazing * d.norm()) d = keepCoordinate(d, opposite);
      p = entry;
      ++r.edgeCrossings;
    } else {
      // Exactly through a vertex: continue in the triangle whose sector of the tangent plane
      // contains the 3D direction (the sectors of the faces around a vertex tile the plane).
      const int vertex = mesh.faces(p.face, corner);
      const Eigen::Vector3d world = jacobianAt(cornerPoint(p.face, corner)) * d;
      int bestFace = -1;
      double bestScore = -std::numeric_limits<double>::infinity();
      Eigen::Vector2d bestDir = Eigen::Vector2d::Zero();
      for (int f : s.vertexFaces[vertex]) {
        if (f == p.face && s.vertexFaces[vertex].size() > 1) continue;
        const int c = localCorner(mesh, f, vertex);
        const Eigen::Vector2d df = leastSquares(jacobianAt(cornerPoint(f, c)), world);
        const Bary rf = rates(df);
        const double score = std::min(rf[(c + 1) % 3], rf[(c + 2) % 3]) / std::max(df.norm(), 1e-300);
        if (score > bestScore) bestScore = score, bestFace = f, bestDir = df;
      }
      const bool interior = [&] {
        for (int f : s.vertexFaces[vertex])
          for (int i = 0; i < 3; ++i)
            if (s.adjacency.neighbourFace[f][i] < 0 &&
                (mesh.faces(f, i) == vertex || mesh.faces(f, (i + 1) % 3) == vertex))
              return false;
        return true;
      }();
      if (!interior && bestScore < -kGrazing) {
        p = exitPoint;
        r.status = TraceStatus::Boundary;
        break;
      }
      const int c = localCorner(mesh, bestFace, vertex);
      d = keepCoordinate(keepCoordinate(bestDir, (c + 1) % 3), (c + 2) % 3);
      p = cornerPoint(bestFace, c);
      ++r.vertexCrossings;
    }
    if (options.recordPath) r.path.push_back(p);
  }
  if (options.recordPath && (r.path.empty() || !(r.path.back() == p))) r.path.push_back(p);
  r.point = p;
  r.direction = d;
  r.remaining = r.status == TraceStatus::Completed ? 0.0 : remaining;
  return r;
}

}  // namespace cw::core
