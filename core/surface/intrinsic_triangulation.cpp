#include "core/surface/intrinsic_triangulation.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>

namespace cw::core {
namespace {

// CGAL widens degenerate faces by this share of the shortest edge (mollification).
constexpr double kMollifyShare = 1e-4;

int faceOf(int h) { return h / 3; }
int nextOf(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
int prevOf(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }

/** Half-edge twins by matching each directed edge with its reverse. */
std::vector<int> twinsOf(const std::vector<std::array<int, 3>>& tris) {
  std::map<std::pair<int, int>, int> directed;
  std::vector<int> twin(3 * tris.size(), -1);
  for (std::size_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int h = static_cast<int>(3 * f) + k;
      const auto key = std::make_pair(tris[f][k], tris[f][(k + 1) % 3]);
      if (!directed.emplace(key, h).second)
        throw InputError("intrinsic triangulation: edge " + std::to_string(key.first) + "-" +
                         std::to_string(key.second) + " is used twice in one direction (not a manifold, or "
                         "inconsistently oriented)");
    }
  for (const auto& [key, h] : directed) {
    const auto it = directed.find({key.second, key.first});
    if (it != directed.end()) twin[static_cast<std::size_t>(h)] = it->second;
  }
  return twin;
}

bool degenerate(const std::array<double, 3>& l) {
  for (int k = 0; k < 3; ++k)
    if (!(l[(k + 1) % 3] + l[(k + 2) % 3] > l[k])) return true;
  return false;
}

/** CGAL's mollification: lengthen every edge by the least amount that gives every face a margin. */
void mollify(IntrinsicTriangulation& m) {
  double shortest = std::numeric_limits<double>::max();
  for (const auto& l : m.lengths)
    for (double x : l)
      if (x > 0) shortest = std::min(shortest, x);
  const double delta = kMollifyShare * shortest;
  double epsilon = 0;
  for (const auto& l : m.lengths)
    for (int k = 0; k < 3; ++k) epsilon = std::max(epsilon, delta - (l[(k + 1) % 3] + l[(k + 2) % 3] - l[k]));
  for (auto& l : m.lengths)
    for (double& x : l) x += epsilon;
}

double lengthOf(const IntrinsicTriangulation& m, int h) { return m.lengths[faceOf(h)][h % 3]; }

/** Sum of the cotangents of the two angles opposite the interior edge of half-edge h. */
double cotanWeight(const IntrinsicTriangulation& m, int h) {
  const int g = m.twin[static_cast<std::size_t>(h)];
  const PlanarTriangle a = layOut(m.lengths[faceOf(h)]), b = layOut(m.lengths[faceOf(g)]);
  return a.cot[(h % 3 + 2) % 3] + b.cot[(g % 3 + 2) % 3];
}

/** An interior edge whose two triangles have four distinct corners and no other shared edge
 *  (a vertex of valence 2 or 3 inside them would make the flip fold the mesh). */
bool flippable(const IntrinsicTriangulation& m, int h) {
  const int g = m.twin[static_cast<std::size_t>(h)];
  const int A = faceOf(h), B = faceOf(g);
  if (m.triangles[A][prevOf(h) % 3] == m.triangles[B][prevOf(g) % 3]) return false;
  for (int s : {nextOf(h), prevOf(h), nextOf(g), prevOf(g)}) {
    const int o = m.twin[static_cast<std::size_t>(s)];
    if (o >= 0 && (faceOf(o) == A || faceOf(o) == B)) return false;
  }
  return true;
}

/** Flips the interior edge of half-edge h (in face A, twin g in face B). A = (a, b, c) with h
 *  from a to b, B = (b, a, d); afterwards A = (c, a, d) and B = (d, b, c), joined by c-d. */
void flip(IntrinsicTriangulation& m, int h, std::vector<int>& edgeHalf, std::vector<int>& edgeOf) {
  const int g = m.twin[static_cast<std::size_t>(h)];
  const int A = faceOf(h), B = faceOf(g);
  const int hn = nextOf(h), hp = prevOf(h), gn = nextOf(g), gp = prevOf(g);
  const int a = m.triangles[A][h % 3], b = m.triangles[A][hn % 3], c = m.triangles[A][hp % 3];
  const int d = m.triangles[B][gp % 3];
  // The new diagonal from the two triangles unfolded into one plane, across a-b.
  const PlanarTriangle ta = layOut({lengthOf(m, h), lengthOf(m, hn), lengthOf(m, hp)});
  const PlanarTriangle tb = layOut({lengthOf(m, g), lengthOf(m, gn), lengthOf(m, gp)});
  // tb has b at the origin and a on +x: mirror it into ta's frame (a at origin, b on +x, d below).
  const Eigen::Vector2d dPos(ta.p[1].x() - tb.p[2].x(), -tb.p[2].y());
  const double diagonal = (ta.p[2] - dPos).norm();

  struct Outer { int half, twin, edge; double length; };
  const Outer outer[4] = {{hp, m.twin[hp], edgeOf[hp], lengthOf(m, hp)}, {gn, m.twin[gn], edgeOf[gn], lengthOf(m, gn)},
                          {gp, m.twin[gp], edgeOf[gp], lengthOf(m, gp)}, {hn, m.twin[hn], edgeOf[hn], lengthOf(m, hn)}};
  const int flipped = edgeOf[h];
  m.triangles[A] = {c, a, d};
  m.triangles[B] = {d, b, c};
  const int slot[4] = {3 * A, 3 * A + 1, 3 * B, 3 * B + 1};
  for (int k = 0; k < 4; ++k) {
    const int s = slot[k];
    m.lengths[faceOf(s)][s % 3] = outer[k].length;
    m.twin[s] = outer[k].twin;
    if (outer[k].twin >= 0) m.twin[outer[k].twin] = s;
    edgeOf[s] = outer[k].edge;
    edgeHalf[outer[k].edge] = s;
  }
  m.lengths[A][2] = m.lengths[B][2] = diagonal;
  m.twin[3 * A + 2] = 3 * B + 2;
  m.twin[3 * B + 2] = 3 * A + 2;
  edgeOf[3 * A + 2] = edgeOf[3 * B + 2] = flipped;
  edgeHalf[flipped] = 3 * A + 2;
  ++m.flips;
}

/** Flips until every interior edge is locally Delaunay (a stack of edges to check, as CGAL). */
void makeDelaunay(IntrinsicTriangulation& m) {
  std::vector<int> edgeHalf, edgeOf(m.twin.size(), -1);
  for (std::size_t h = 0; h < m.twin.size(); ++h)
    if (edgeOf[h] < 0) {
      edgeOf[h] = static_cast<int>(edgeHalf.size());
      if (m.twin[h] >= 0) edgeOf[static_cast<std::size_t>(m.twin[h])] = edgeOf[h];
      edgeHalf.push_back(static_cast<int>(h));
    }
  std::vector<int> stack(edgeHalf.size());
  for (std::size_t e = 0; e < stack.size(); ++e) stack[e] = static_cast<int>(stack.size() - 1 - e);
  std::vector<char> queued(edgeHalf.size(), 1);
  while (!stack.empty()) {
    const int e = stack.back();
    stack.pop_back();
    queued[static_cast<std::size_t>(e)] = 0;
    const int h = edgeHalf[static_cast<std::size_t>(e)];
    if (m.twin[static_cast<std::size_t>(h)] < 0 || !flippable(m, h) || cotanWeight(m, h) >= 0) continue;
    flip(m, h, edgeHalf, edgeOf);
    const int A = faceOf(edgeHalf[static_cast<std::size_t>(e)]), B = faceOf(m.twin[edgeHalf[static_cast<std::size_t>(e)]]);
    for (int s : {3 * A, 3 * A + 1, 3 * B, 3 * B + 1}) {
      const int outerEdge = edgeOf[static_cast<std::size_t>(s)];
      if (queued[static_cast<std::size_t>(outerEdge)]) continue;
      queued[static_cast<std::size_t>(outerEdge)] = 1;
      stack.push_back(outerEdge);
    }
  }
  double sum = 0;
  for (int h : edgeHalf) sum += lengthOf(m, h);
  m.meanEdgeLength = edgeHalf.empty() ? 0.0 : sum / static_cast<double>(edgeHalf.size());
}

}  // namespace

PlanarTriangle layOut(const std::array<double, 3>& l) {
  PlanarTriangle t;
  const double a = l[0], b = l[1], c = l[2];  // 0-1, 1-2, 2-0
  const double x = (a * a + c * c - b * b) / (2 * a);
  const double y = std::sqrt(std::max(0.0, c * c - x * x));
  t.p[0] = Eigen::Vector2d::Zero();
  t.p[1] = Eigen::Vector2d(a, 0);
  t.p[2] = Eigen::Vector2d(x, y);
  t.area = 0.5 * a * y;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d u = t.p[(k + 1) % 3] - t.p[k], v = t.p[(k + 2) % 3] - t.p[k];
    t.cot[k] = u.dot(v) / (2 * t.area);
  }
  return t;
}

IntrinsicTriangulation intrinsicDelaunay(const LimitTessellation& t) {
  IntrinsicTriangulation m;
  m.vertexCount = static_cast<int>(t.positions.rows());
  m.triangles.resize(static_cast<std::size_t>(t.triangles.rows()));
  m.lengths.resize(m.triangles.size());
  bool anyDegenerate = false;
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) m.triangles[f][k] = t.triangles(static_cast<Eigen::Index>(f), k);
    for (int k = 0; k < 3; ++k)
      m.lengths[f][k] = (t.positions.row(m.triangles[f][k]) - t.positions.row(m.triangles[f][(k + 1) % 3])).norm();
    anyDegenerate = anyDegenerate || degenerate(m.lengths[f]);
  }
  m.twin = twinsOf(m.triangles);
  if (anyDegenerate) mollify(m);
  makeDelaunay(m);
  return m;
}

}  // namespace cw::core
