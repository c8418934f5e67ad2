// The printability checks, all from CGAL's Polygon Mesh Processing.
#include "core/fabrication/solid_check.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <tbb/task_arena.h>

#include <array>

namespace cw::core {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

Mesh toSurfaceMesh(const SolidMesh& m) {
  std::vector<Kernel::Point_3> points;
  points.reserve(m.vertices.size());
  for (const Eigen::Vector3d& v : m.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(m.triangles.size());
  for (const Eigen::Vector3i& t : m.triangles)
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, faces, mesh);
  return mesh;
}

bool isManifold(const SolidMesh& m) {
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(m.triangles.size());
  for (const Eigen::Vector3i& t : m.triangles) {
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= m.vertices.size()) return false;
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
  }
  return PMP::is_polygon_soup_a_polygon_mesh(faces);
}

void componentsOf(const SolidMesh& solid, Mesh& mesh, SolidCheck& c) {
  auto faceComponent = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:component", 0).first;
  c.components = static_cast<int>(PMP::connected_components(mesh, faceComponent));
  c.vertexComponent.assign(solid.vertices.size(), -1);
  c.componentVolume.assign(static_cast<std::size_t>(c.components), 0.0);
  // polygon_soup_to_polygon_mesh keeps the soup's vertex and face order.
  for (Mesh::Face_index f : mesh.faces()) {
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
  c.manifold = isManifold(solid);
  if (!c.manifold) return c;
  Mesh mesh = toSurfaceMesh(solid);
  c.closed = CGAL::is_closed(mesh);
  c.area = PMP::area(mesh);
  componentsOf(solid, mesh, c);
  if (!c.closed) return c;
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  arena.execute([&] { c.selfIntersecting = PMP::does_self_intersect<CGAL::Parallel_if_available_tag>(mesh); });
  if (c.selfIntersecting) return c;
  c.volume = PMP::volume(mesh);
  // A closed, connected surface without self-intersections bounds one region: its signed
  // volume is positive exactly when it faces outward. CGAL's test covers one component.
  c.outwardOriented = c.components == 1 ? PMP::is_outward_oriented(mesh) : true;
  for (double v : c.componentVolume) c.outwardOriented = c.outwardOriented && v > 0;
  return c;
}

}  // namespace cw::core
