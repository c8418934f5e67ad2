// Heat-method geodesic distances on a limit tessellation. CGAL's heat method compiles slowly and
// pulls in Eigen's sparse solvers, so it stays in this file.
#include "core/surface/geodesic_distance.h"

#include "core/util/input_error.h"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <list>
#include <map>
#include <mutex>

namespace cw::core {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Vertex = Mesh::Vertex_index;
// Intrinsic Delaunay: the tessellation's triangles are far from Delaunay near irregular
// vertices, and the direct method's cotangent weights go negative there.
using Heat = CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;

}  // namespace

struct GeodesicDistance::Impl {
  const LimitSurface* surface = nullptr;
  LimitTessellation tessellation;
  Mesh mesh;
  std::unique_ptr<Heat> heat;

  std::mutex mutex;
  int solves = 0;
  // Least recently used source sets at the back.
  std::list<std::pair<std::vector<int>, std::shared_ptr<const std::vector<double>>>> cache;

  int snap(const SurfacePoint& p) const {
    const auto [tri, bary] = tessellation.locate(surface->checkedPoint(p));
    int corner = 0;
    bary.maxCoeff(&corner);
    return tessellation.triangles(tri, corner);
  }
};

GeodesicDistance::GeodesicDistance(const LimitSurface& surface, int level) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.surface = &surface;
  s.tessellation = surface.tessellate(level);
  const LimitTessellation& t = s.tessellation;
  for (Eigen::Index v = 0; v < t.positions.rows(); ++v)
    s.mesh.add_vertex(Kernel::Point_3(t.positions(v, 0), t.positions(v, 1), t.positions(v, 2)));
  for (Eigen::Index f = 0; f < t.triangles.rows(); ++f)
    if (s.mesh.add_face(Vertex(t.triangles(f, 0)), Vertex(t.triangles(f, 1)), Vertex(t.triangles(f, 2))) ==
        Mesh::null_face())
      throw InputError("geodesic distance: the limit tessellation is not a manifold mesh (face " +
                       std::to_string(f) + ")");
  s.heat = std::make_unique<Heat>(s.mesh);
}

GeodesicDistance::~GeodesicDistance() = default;

const LimitTessellation& GeodesicDistance::tessellation() const { return impl_->tessellation; }

std::shared_ptr<const std::vector<double>> GeodesicDistance::vertexDistances(
    std::span<const SurfacePoint> sources) const {
  Impl& s = *impl_;
  if (sources.empty()) throw InputError("geodesic distance: the source set is empty");
  std::vector<int> key;
  key.reserve(sources.size());
  for (const SurfacePoint& p : sources) key.push_back(s.snap(p));
  std::sort(key.begin(), key.end());
  key.erase(std::unique(key.begin(), key.end()), key.end());

  std::lock_guard lock(s.mutex);
  for (auto it = s.cache.begin(); it != s.cache.end(); ++it)
    if (it->first == key) {
      s.cache.splice(s.cache.begin(), s.cache, it);
      return s.cache.front().second;
    }
  s.heat->clear_sources();
  for (int v : key) s.heat->add_source(Vertex(v));
  auto distanceMap = s.mesh.add_property_map<Vertex, double>("v:curvework_distance", 0.0).first;
  s.heat->estimate_geodesic_distances(distanceMap);
  auto result = std::make_shared<std::vector<double>>(s.mesh.number_of_vertices());
  for (Vertex v : s.mesh.vertices()) (*result)[v.idx()] = std::max(distanceMap[v], 0.0);
  s.mesh.remove_property_map(distanceMap);
  ++s.solves;
  s.cache.emplace_front(std::move(key), result);
  if (s.cache.size() > kCacheCapacity) s.cache.pop_back();
  return result;
}

double GeodesicDistance::distance(std::span<const SurfacePoint> sources, const SurfacePoint& target) const {
  return distances(sources, std::span<const SurfacePoint>(&target, 1)).front();
}

std::vector<double> GeodesicDistance::distances(std::span<const SurfacePoint> sources,
                                                std::span<const SurfacePoint> targets) const {
  const auto field = vertexDistances(sources);
  const LimitTessellation& t = impl_->tessellation;
  std::vector<double> out;
  out.reserve(targets.size());
  for (const SurfacePoint& p : targets) {
    const auto [tri, bary] = t.locate(impl_->surface->checkedPoint(p));
    double d = 0;
    for (int k = 0; k < 3; ++k) d += bary[k] * (*field)[t.triangles(tri, k)];
    out.push_back(d);
  }
  return out;
}

int GeodesicDistance::solveCount() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->solves;
}

}  // namespace cw::core
