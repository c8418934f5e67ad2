// Heat-method geodesic distances on a limit tessellation. CGAL's heat method compiles slowly and
// pulls in Eigen's sparse solvers, so it stays in this file.
#include "core/surface/geodesic_distance.h"

#include "core/util/input_error.h"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <list>
#include <map>
#include <mutex>
#include <thread>

namespace cw::core {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Vertex = Mesh::Vertex_index;
// Intrinsic Delaunay: the tessellation's triangles are far from Delaunay near irregular
// vertices, and the direct method's cotangent weights go negative there.
using Heat = CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;

/** One heat-method instance over its own copy of the tessellation mesh: CGAL's solver keeps
 *  per-solve state and property maps in the mesh, so parallel solves need one each. */
struct HeatSolver {
  Mesh mesh;
  std::unique_ptr<Heat> heat;

  explicit HeatSolver(const LimitTessellation& t) {
    for (Eigen::Index v = 0; v < t.positions.rows(); ++v)
      mesh.add_vertex(Kernel::Point_3(t.positions(v, 0), t.positions(v, 1), t.positions(v, 2)));
    for (Eigen::Index f = 0; f < t.triangles.rows(); ++f)
      if (mesh.add_face(Vertex(t.triangles(f, 0)), Vertex(t.triangles(f, 1)), Vertex(t.triangles(f, 2))) ==
          Mesh::null_face())
        throw InputError("geodesic distance: the limit tessellation is not a manifold mesh (face " +
                         std::to_string(f) + ")");
    heat = std::make_unique<Heat>(mesh);
  }

  std::vector<double> solve(const std::vector<int>& sources) {
    heat->clear_sources();
    for (int v : sources) heat->add_source(Vertex(v));
    auto distanceMap = mesh.add_property_map<Vertex, double>("v:curvework_distance", 0.0).first;
    heat->estimate_geodesic_distances(distanceMap);
    std::vector<double> result(mesh.number_of_vertices());
    for (Vertex v : mesh.vertices()) result[v.idx()] = std::max(distanceMap[v], 0.0);
    mesh.remove_property_map(distanceMap);
    return result;
  }
};

}  // namespace

struct GeodesicDistance::Impl {
  const LimitSurface* surface = nullptr;
  LimitTessellation tessellation;
  std::unique_ptr<HeatSolver> solver;
  std::vector<std::unique_ptr<HeatSolver>> extraSolvers;  ///< for distancesFromEach's other threads

  std::mutex mutex;       ///< guards solver, extraSolvers (their creation), cache and solves
  std::mutex batchMutex;  ///< held through a distancesFromEach batch
  int solves = 0;
  // Least recently used source sets at the back.
  std::list<std::pair<std::vector<int>, std::shared_ptr<const std::vector<double>>>> cache;

  int snap(const SurfacePoint& p) const {
    const auto [tri, bary] = tessellation.locate(surface->checkedPoint(p));
    int corner = 0;
    bary.maxCoeff(&corner);
    return tessellation.triangles(tri, corner);
  }
  double interpolate(const std::vector<double>& field, const SurfacePoint& p) const {
    const auto [tri, bary] = tessellation.locate(surface->checkedPoint(p));
    double d = 0;
    for (int k = 0; k < 3; ++k) d += bary[k] * field[tessellation.triangles(tri, k)];
    return d;
  }
};

GeodesicDistance::GeodesicDistance(const LimitSurface& surface, int level) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.surface = &surface;
  s.tessellation = surface.tessellate(level);
  s.solver = std::make_unique<HeatSolver>(s.tessellation);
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
  auto result = std::make_shared<std::vector<double>>(s.solver->solve(key));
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
  std::vector<double> out;
  out.reserve(targets.size());
  for (const SurfacePoint& p : targets) out.push_back(impl_->interpolate(*field, p));
  return out;
}

std::vector<std::vector<double>> GeodesicDistance::distancesFromEach(std::span<const SurfacePoint> sources,
                                                                     const std::vector<std::vector<SurfacePoint>>& targets,
                                                                     int threads,
                                                                     const std::function<bool(double)>& progress) const {
  Impl& s = *impl_;
  if (targets.size() != sources.size()) throw InputError("geodesic distance: one target list per source is needed");
  if (threads < 1) throw InputError("geodesic distance: the thread count must be at least 1");
  std::vector<int> snapped(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) snapped[i] = s.snap(sources[i]);
  for (const auto& list : targets)
    for (const SurfacePoint& p : list) s.surface->checkedPoint(p);  // bad input before any work
  threads = std::clamp(threads, 1, std::max(1, static_cast<int>(sources.size())));
  std::lock_guard batchLock(s.batchMutex);  // the extra solvers serve one batch at a time
  if (static_cast<int>(s.extraSolvers.size()) < threads - 1) s.extraSolvers.resize(static_cast<std::size_t>(threads - 1));
  std::vector<std::vector<double>> out(sources.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  auto solveOne = [&](HeatSolver& solver, std::size_t i) {
    const std::vector<double> field = solver.solve({snapped[i]});
    out[i].reserve(targets[i].size());
    for (const SurfacePoint& p : targets[i]) out[i].push_back(s.interpolate(field, p));
    ++done;
  };
  std::vector<std::thread> workers;
  std::mutex errorMutex;
  std::exception_ptr error;
  for (int t = 0; t + 1 < threads; ++t)
    workers.emplace_back([&, t] {
      std::unique_ptr<HeatSolver>& solver = s.extraSolvers[static_cast<std::size_t>(t)];
      try {
        if (!solver) solver = std::make_unique<HeatSolver>(s.tessellation);  // built here: in parallel too
      } catch (...) {
        return;  // (out of memory: the main solver was built from the same mesh) the others do its share
      }
      try {
        for (std::size_t i; !stop && (i = next++) < sources.size();) solveOne(*solver, i);
      } catch (...) {
        std::lock_guard lock(errorMutex);
        error = std::current_exception();
        stop = true;
      }
    });
  bool cancelled = false;
  try {
    std::lock_guard lock(s.mutex);  // the main solver also serves vertexDistances
    for (std::size_t i; !stop && (i = next++) < sources.size();) {
      if (progress && !progress(static_cast<double>(done) / static_cast<double>(sources.size()))) {
        cancelled = stop = true;
        break;
      }
      solveOne(*s.solver, i);
    }
  } catch (...) {
    std::lock_guard lock(errorMutex);
    error = std::current_exception();
    stop = true;
  }
  for (std::thread& w : workers) w.join();  // before anything leaves this scope
  {
    std::lock_guard lock(s.mutex);
    s.solves += static_cast<int>(done.load());
  }
  if (error) std::rethrow_exception(error);
  if (cancelled) return {};
  return out;
}

int GeodesicDistance::solveCount() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->solves;
}

}  // namespace cw::core
