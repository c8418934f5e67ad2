// The printability checks: topology here (linear, parallel), geometry from CGAL's Polygon Mesh
// Processing (closed, self-intersections, volume, orientation, components).
#include "core/fabrication/solid_check.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <tbb/parallel_for.h>
#include <tbb/blocked_range.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <numeric>
#include <optional>
#include <tuple>

namespace cw::core {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

/** Slabs per thread of the self-intersection test: more than one, so an unlucky slab full of
 *  faces does not leave the other threads idle. */
constexpr int kSlabsPerThread = 8;

/** The faces around each vertex, as (next, previous) vertex pairs grouped by vertex. */
struct VertexLinks {
  std::vector<std::size_t> offset;      ///< vertex v's pairs are [offset[v], offset[v + 1])
  std::vector<std::pair<int, int>> link;
};

/** Nothing when a face names a vertex out of range or the same vertex twice. */
std::optional<VertexLinks> vertexLinks(const SolidMesh& m) {
  const std::size_t n = m.vertices.size();
  VertexLinks l;
  l.offset.assign(n + 1, 0);
  for (const Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= n || t[k] == t[(k + 1) % 3]) return std::nullopt;
      ++l.offset[static_cast<std::size_t>(t[k]) + 1];
    }
  std::partial_sum(l.offset.begin(), l.offset.end(), l.offset.begin());
  l.link.resize(3 * m.triangles.size());
  std::vector<std::size_t> fill(l.offset.begin(), l.offset.end() - 1);
  for (const Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k) l.link[fill[static_cast<std::size_t>(t[k])]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};
  return l;
}

/** At one vertex: no edge leaves or enters it twice (so every edge lies on at most two faces,
 *  in opposite directions), and the opposite edges of its faces form one path or loop (two or
 *  more would mean several sheets of surface touch there). */
bool manifoldAt(const std::pair<int, int>* first, const std::pair<int, int>* last) {
  thread_local std::vector<int> out, in, ids, parent;
  out.clear();
  in.clear();
  for (auto c = first; c != last; ++c) out.push_back(c->first), in.push_back(c->second);
  std::sort(out.begin(), out.end());
  std::sort(in.begin(), in.end());
  if (std::adjacent_find(out.begin(), out.end()) != out.end() || std::adjacent_find(in.begin(), in.end()) != in.end())
    return false;
  ids.assign(out.begin(), out.end());
  ids.insert(ids.end(), in.begin(), in.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  parent.resize(ids.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)];
    return x;
  };
  auto id = [&](int v) { return static_cast<int>(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin()); };
  int parts = static_cast<int>(ids.size());
  for (auto c = first; c != last; ++c) {
    const int x = root(id(c->first)), y = root(id(c->second));
    if (x != y) parent[static_cast<std::size_t>(x)] = y, --parts;
  }
  return parts == 1;
}

/** A 2-manifold (with or without border): manifoldAt every vertex. CGAL's
 *  is_polygon_soup_a_polygon_mesh answers the same, but took 4.2 to 7.0 s on the 2.2 million
 *  triangles of the packed bunny's solid (it keeps a set per vertex); grouping the faces by
 *  vertex and checking the vertices in parallel takes a few tenths of a second. */
bool isManifold(const SolidMesh& m) {
  const std::optional<VertexLinks> l = vertexLinks(m);
  if (!l) return false;
  std::atomic<bool> ok{true};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.vertices.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v < r.end() && ok; ++v)
      if (l->offset[v] != l->offset[v + 1] && !manifoldAt(&l->link[l->offset[v]], &l->link[0] + l->offset[v + 1]))
        ok = false;
  });
  return ok;
}

/** The solid as a CGAL surface mesh with the same vertex and face order; nothing if a face
 *  cannot be added (only a non-manifold input does that). */
std::optional<Mesh> toSurfaceMesh(const SolidMesh& m) {
  Mesh mesh;
  mesh.reserve(static_cast<Mesh::size_type>(m.vertices.size()), static_cast<Mesh::size_type>(3 * m.triangles.size() / 2),
               static_cast<Mesh::size_type>(m.triangles.size()));
  for (const Eigen::Vector3d& v : m.vertices) mesh.add_vertex(Kernel::Point_3(v.x(), v.y(), v.z()));
  auto vertex = [](int i) { return Mesh::Vertex_index(static_cast<Mesh::size_type>(i)); };
  for (const Eigen::Vector3i& t : m.triangles)
    if (mesh.add_face(vertex(t[0]), vertex(t[1]), vertex(t[2])) == Mesh::null_face()) return std::nullopt;
  return mesh;
}

/** CGAL's self-intersection test, run on slabs of the solid across its longest axis in
 *  parallel: two faces that intersect overlap in that axis, so both lie in some slab. CGAL's own
 *  parallel mode shuffles the faces and split its boxes in four; on the packed bunny's solid it
 *  took 6.4 to 7.7 s against 4.8 to 6.2 s sequential (2 cores). */
bool selfIntersects(const Mesh& mesh, const SolidMesh& m, int threads) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : m.vertices) box.extend(v);
  int axis = 0;
  box.diagonal().maxCoeff(&axis);
  const int slabs = kSlabsPerThread * threads;
  const double lo = box.min()[axis], width = std::max(box.diagonal()[axis], 1e-300) / slabs;
  std::vector<std::vector<Mesh::Face_index>> faces(static_cast<std::size_t>(slabs));
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const Eigen::Vector3i& t = m.triangles[f];
    const double a = m.vertices[t[0]][axis], b = m.vertices[t[1]][axis], c = m.vertices[t[2]][axis];
    const int s0 = std::clamp(static_cast<int>((std::min({a, b, c}) - lo) / width), 0, slabs - 1);
    const int s1 = std::clamp(static_cast<int>((std::max({a, b, c}) - lo) / width), 0, slabs - 1);
    for (int s = s0; s <= s1; ++s) faces[static_cast<std::size_t>(s)].emplace_back(static_cast<Mesh::size_type>(f));
  }
  std::atomic<bool> found{false};
  tbb::parallel_for(0, slabs, [&](int s) {
    if (!found && PMP::does_self_intersect<CGAL::Sequential_tag>(faces[static_cast<std::size_t>(s)], mesh)) found = true;
  });
  return found;
}

void componentsOf(const SolidMesh& solid, Mesh& mesh, SolidCheck& c) {
  auto faceComponent = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:component", 0).first;
  c.components = static_cast<int>(PMP::connected_components(mesh, faceComponent));
  c.vertexComponent.assign(solid.vertices.size(), -1);
  c.componentVolume.assign(static_cast<std::size_t>(c.components), 0.0);
  for (Mesh::Face_index f : mesh.faces()) {  // the mesh keeps the solid's vertex and face order
    const int comp = static_cast<int>(faceComponent[f]);
    const Eigen::Vector3i& t = solid.triangles[f.idx()];
    for (int k = 0; k < 3; ++k) c.vertexComponent[static_cast<std::size_t>(t[k])] = comp;
    c.componentVolume[static_cast<std::size_t>(comp)] +=
        solid.vertices[t[0]].dot(solid.vertices[t[1]].cross(solid.vertices[t[2]])) / 6.0;
  }
}

}  // namespace

std::string SolidCheck::problem() const {
  if (!manifold) return "the solid is not a 2-manifold (an edge on more than two faces or a pinched vertex)";
  if (!closed) return "the solid is not closed (it has border edges)";
  if (selfIntersecting) return "the solid intersects itself";
  if (!outwardOriented) return "the solid is not oriented outward";
  if (!(volume > 0)) return "the solid encloses no volume";
  return {};
}

SolidCheck checkSolid(const SolidMesh& solid, int threads) {
  SolidCheck c;
  if (solid.empty()) return c;
  const int n = threads > 0 ? threads : tbb::info::default_concurrency();
  tbb::task_arena arena(n);
  arena.execute([&] { c.manifold = isManifold(solid); });
  std::optional<Mesh> built = c.manifold ? toSurfaceMesh(solid) : std::nullopt;
  c.manifold = built.has_value();
  if (!c.manifold) return c;
  Mesh& mesh = *built;
  c.closed = CGAL::is_closed(mesh);
  c.area = PMP::area(mesh);
  componentsOf(solid, mesh, c);
  if (!c.closed) return c;
  arena.execute([&] { c.selfIntersecting = selfIntersects(mesh, solid, n); });
  if (c.selfIntersecting) return c;
  c.volume = PMP::volume(mesh);
  // A closed, connected surface without self-intersections bounds one region: its signed
  // volume is positive exactly when it faces outward. CGAL's test covers one component.
  c.outwardOriented = c.components == 1 ? PMP::is_outward_oriented(mesh) : true;
  for (double v : c.componentVolume) c.outwardOriented = c.outwardOriented && v > 0;
  return c;
}

}  // namespace cw::core
