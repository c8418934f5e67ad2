// Mesh repair with CGAL's Polygon Mesh Processing: the soup steps first (what a file can hold
// that no halfedge mesh can), then the mesh steps.
#include "core/mesh/mesh_repair.h"

#include "core/mesh/mesh_validation.h"
#include "core/util/input_error.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <sstream>

namespace cw::core {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Polygon = std::vector<std::size_t>;

void checkRepairable(const PolygonSoup& soup) {
  for (std::size_t v = 0; v < soup.vertices.size(); ++v)
    if (!soup.vertices[v].allFinite())
      throw InputError("vertex " + std::to_string(v) + " has a non-finite coordinate (not repairable)");
  for (std::size_t f = 0; f < soup.polygons.size(); ++f)
    for (int i : soup.polygons[f])
      if (i < 0 || static_cast<std::size_t>(i) >= soup.vertices.size())
        throw InputError("face " + std::to_string(f) + " refers to vertex " + std::to_string(i) + ", but there are " +
                         std::to_string(soup.vertices.size()) + " vertices (not repairable)");
}

/** Faces that name a vertex twice: consecutive repeats are dropped; a face left with fewer than
 *  three corners, or still naming a vertex twice (pinched), is removed. */
int removeRepeatingFaces(std::vector<Polygon>& polygons) {
  int removed = 0;
  std::vector<Polygon> kept;
  for (Polygon p : polygons) {
    p.erase(std::unique(p.begin(), p.end()), p.end());
    while (p.size() > 1 && p.front() == p.back()) p.pop_back();
    const std::set<std::size_t> distinct(p.begin(), p.end());
    if (p.size() < 3 || distinct.size() != p.size()) {
      ++removed;
      continue;
    }
    kept.push_back(std::move(p));
  }
  polygons = std::move(kept);
  return removed;
}

/** Whether b is a in the opposite winding (same positions, reversed cyclic order). A face with
 *  no area is not counted: it is removed later, flipped or not. */
bool reversed(const std::vector<Point>& pa, const Polygon& a, const std::vector<Point>& pb, const Polygon& b) {
  if (a.size() != b.size() || a.size() < 3 || CGAL::collinear(pa[a[0]], pa[a[1]], pa[a[2]])) return false;
  const std::size_t n = a.size();
  for (std::size_t shift = 0; shift < n; ++shift)
    if (pb[b[shift]] == pa[a[0]]) {
      for (std::size_t k = 0; k < n; ++k)
        if (!(pb[b[(shift + n - k) % n]] == pa[a[k]])) return false;
      return !(pb[b[(shift + 1) % n]] == pa[a[1]]);
    }
  return false;
}

int fillSmallHoles(Mesh& mesh, int maxEdges) {
  std::vector<Mesh::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(cycles));
  int filled = 0;
  for (Mesh::Halfedge_index h : cycles) {
    int edges = 0;
    for (Mesh::Halfedge_index c = h;;) {
      ++edges;
      c = mesh.next(c);
      if (c == h || edges > maxEdges) break;
    }
    if (edges > maxEdges) continue;
    std::vector<Mesh::Face_index> added;
    PMP::triangulate_hole(mesh, h, std::back_inserter(added));
    filled += !added.empty();
  }
  return filled;
}

PolygonSoup toSoup(Mesh& mesh) {
  mesh.collect_garbage();
  PolygonSoup out;
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (Mesh::Face_index f : mesh.faces()) {
    std::vector<int> poly;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) poly.push_back(static_cast<int>(v.idx()));
    out.polygons.push_back(std::move(poly));
  }
  return out;
}

/** Polygons become fans of triangles, as strict validation triangulates them, and the fans'
 *  triangles that validation would call zero-area are dropped (counted as degenerate). CGAL's
 *  triangulate_faces (a constrained triangulation per face) would handle concave faces better,
 *  but crashed on a fuzzed file (tests/data/regressions/fuzz-repair-cgal-null-reference.off). */
int triangulateAsFans(const std::vector<Point>& points, std::vector<Polygon>& polygons) {
  const auto at = [&](std::size_t i) { return Eigen::Vector3d(points[i].x(), points[i].y(), points[i].z()); };
  std::vector<Polygon> out;
  out.reserve(polygons.size());
  int dropped = 0;
  for (const Polygon& p : polygons)
    for (std::size_t j = 1; j + 1 < p.size(); ++j) {
      if (p.size() > 3 && hasZeroArea(at(p[0]), at(p[j]), at(p[j + 1]))) {
        ++dropped;
        continue;
      }
      out.push_back({p[0], p[j], p[j + 1]});
    }
  polygons = std::move(out);
  return dropped;
}

/** CGAL's steps assume a valid halfedge structure and can leave a broken one on inputs they do
 *  not expect (fuzzing found faces whose halfedge cycle never closed, so reading them back never
 *  returned): check after each step that changes connectivity. */
void requireClosedFaces(const Mesh& mesh, const char* after) {
  const std::size_t most = mesh.number_of_halfedges();
  for (Mesh::Face_index f : mesh.faces()) {
    std::size_t steps = 0;
    const Mesh::Halfedge_index start = mesh.halfedge(f);
    Mesh::Halfedge_index h = start;
    do {
      h = mesh.next(h);
      if (++steps > most || mesh.face(h) != f)
        throw InputError(std::string("the repair could not make a surface of it (") + after +
                         " left faces that do not close)");
    } while (h != start);
  }
}

/** At the end, all of CGAL's own checks (isolated vertices are gone by then). */
void requireValid(const Mesh& mesh) {
  requireClosedFaces(mesh, "the repair");
  if (!CGAL::is_valid_polygon_mesh(mesh))
    throw InputError("the repair could not make a surface of it (its halfedge structure is not valid)");
}

/** The mesh steps: zero-area faces, outward orientation, isolated vertices, small holes. */
void repairMesh(Mesh& mesh, const MeshRepairOptions& options, MeshRepairReport& r) {
  const auto faces = static_cast<int>(mesh.number_of_faces());
  PMP::remove_degenerate_faces(mesh);
  mesh.collect_garbage();
  requireClosedFaces(mesh, "removing degenerate faces");
  r.degenerateFaces += faces - static_cast<int>(mesh.number_of_faces());
  if (CGAL::is_closed(mesh) && mesh.number_of_faces() > 0 && !PMP::is_outward_oriented(mesh)) {
    PMP::reverse_face_orientations(mesh);
    r.flippedFaces = static_cast<int>(mesh.number_of_faces()) - r.flippedFaces;  // those not flipped before now are
  }
  r.isolatedVertices += static_cast<int>(PMP::remove_isolated_vertices(mesh));
  if (options.fillHolesUpTo > 0) r.filledHoles = fillSmallHoles(mesh, options.fillHolesUpTo);
  requireValid(mesh);
}

}  // namespace

bool MeshRepairReport::changed() const { return !changes().empty(); }

std::vector<std::string> MeshRepairReport::changes() const {
  std::vector<std::string> out;
  auto add = [&](int n, const char* what) {
    if (n > 0) out.push_back(std::to_string(n) + " " + what);
  };
  add(mergedVertices, "duplicate vertices merged");
  add(degenerateFaces, "degenerate faces removed (a repeated vertex or no area)");
  add(duplicateFaces, "duplicate faces removed");
  add(splitVertices, "vertices split where surface sheets met");
  add(flippedFaces, "faces flipped to a consistent orientation");
  add(isolatedVertices, "unused vertices dropped");
  add(filledHoles, "holes filled");
  return out;
}

std::string MeshRepairReport::summary() const {
  const std::vector<std::string> c = changes();
  if (c.empty()) return "nothing to repair";
  std::ostringstream s;
  for (std::size_t i = 0; i < c.size(); ++i) s << (i ? ", " : "") << c[i];
  return s.str();
}

PolygonSoup repairSoup(const PolygonSoup& soup, const MeshRepairOptions& options, MeshRepairReport* report) {
  checkRepairable(soup);
  MeshRepairReport r;
  std::vector<Point> points;
  for (const Eigen::Vector3d& v : soup.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<Polygon> polygons;
  for (const auto& p : soup.polygons) polygons.emplace_back(p.begin(), p.end());
  r.mergedVertices = static_cast<int>(PMP::merge_duplicate_points_in_polygon_soup(points, polygons));
  r.degenerateFaces = removeRepeatingFaces(polygons);
  r.duplicateFaces = static_cast<int>(PMP::merge_duplicate_polygons_in_polygon_soup(points, polygons));
  r.degenerateFaces += triangulateAsFans(points, polygons);
  const std::size_t isolatedBefore = points.size();
  const std::vector<Point> pointsBefore = points;
  const std::vector<Polygon> polygonsBefore = polygons;
  PMP::orient_polygon_soup(points, polygons);  // splits what cannot be one sheet, then orients
  r.splitVertices = static_cast<int>(points.size() - isolatedBefore);
  for (std::size_t f = 0; f < polygons.size() && f < polygonsBefore.size(); ++f)
    r.flippedFaces += reversed(pointsBefore, polygonsBefore[f], points, polygons[f]);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw InputError("the repair could not make one surface of it (its faces still meet as no surface can)");
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  requireClosedFaces(mesh, "building the surface");
  repairMesh(mesh, options, r);
  if (report) *report = r;
  return toSoup(mesh);
}

}  // namespace cw::core
