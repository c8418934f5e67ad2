#pragma once
#include "core/surface/limit_surface.h"

#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace cw::core {

/** Geodesic distances on the limit surface: CGAL's heat method (intrinsic Delaunay variant) on
 *  a limit tessellation, one solve per source set, cached. Accuracy is first order in the
 *  tessellation's edge length: sources snap to their nearest tessellation vertex and targets
 *  interpolate linearly inside their tessellation triangle.
 *
 *  Keeps a reference to `surface`, which must outlive it. Safe to query from several threads
 *  (queries take a lock; solves are serialised). */
class GeodesicDistance {
public:
  /** Tessellates `surface` at `level` (2^level segments per base edge) and prefactors the heat
   *  method's matrices. */
  explicit GeodesicDistance(const LimitSurface& surface, int level = 3);
  ~GeodesicDistance();
  GeodesicDistance(const GeodesicDistance&) = delete;
  GeodesicDistance& operator=(const GeodesicDistance&) = delete;

  const LimitTessellation& tessellation() const;

  /** Distance from the nearest source to every tessellation vertex. Cached: the same source
   *  set (in any order, after snapping) returns the same vector without solving again. Throws
   *  InputError for an empty or invalid source set. */
  std::shared_ptr<const std::vector<double>> vertexDistances(std::span<const SurfacePoint> sources) const;
  /** Distance from the nearest source to `target`. */
  double distance(std::span<const SurfacePoint> sources, const SurfacePoint& target) const;
  /** Distances to several targets from one source set (one solve at most). */
  std::vector<double> distances(std::span<const SurfacePoint> sources, std::span<const SurfacePoint> targets) const;

  /** Distances for many single sources at once, solved in parallel on `threads` threads (each
   *  with its own copy of the heat method's matrices, built on first use and kept):
   *  result[i][k] = distance from sources[i] to targets[i][k], as distances() gives them.
   *  `progress` (fraction of the sources done) is called from the calling thread; returning
   *  false stops all workers and gives an empty result. Bypasses the cache. */
  std::vector<std::vector<double>> distancesFromEach(std::span<const SurfacePoint> sources,
                                                     const std::vector<std::vector<SurfacePoint>>& targets, int threads,
                                                     const std::function<bool(double)>& progress = {}) const;

  /** Number of heat-method solves run so far (cache misses). */
  int solveCount() const;
  /** Source sets kept; the least recently used one is dropped beyond this. */
  static constexpr std::size_t kCacheCapacity = 32;

  struct Impl;

private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace cw::core
