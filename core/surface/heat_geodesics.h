#pragma once
#include "core/surface/heat_system.h"
#include "core/surface/intrinsic_triangulation.h"
#include "core/surface/limit_surface.h"

#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace cw::core {

/** Heat-method geodesic distances (Crane et al. 2013) for many single sources at once: the
 *  same method, systems and answers as GeodesicDistance (CGAL's heat method with intrinsic
 *  Delaunay, on the same limit tessellation and time step), built here so that the sources are
 *  solved in blocks: each block of kBlock sources is one pass through the factors (matrix
 *  products over each supernode instead of one triangular solve per source), and the
 *  gradients and divergences of a block share one walk over the triangles.
 *
 *  Why not only near each source: cropping the surface to patches of 3 to 5 search radii, or
 *  letting far-apart sources share a solve, moves the distances by 0.6 to 2% (measured on the
 *  bunny; docs/benchmarks.md), since the heat method's Poisson step is global.
 *
 *  Sources snap to their nearest tessellation vertex and targets interpolate inside their
 *  tessellation triangle, as in GeodesicDistance. Keeps a reference to `surface`. */
class HeatGeodesics {
public:
  /** Tessellates at `level`, builds the intrinsic Delaunay triangulation and factorises. */
  explicit HeatGeodesics(const LimitSurface& surface, int level = 2);
  ~HeatGeodesics();
  HeatGeodesics(const HeatGeodesics&) = delete;
  HeatGeodesics& operator=(const HeatGeodesics&) = delete;

  const LimitTessellation& tessellation() const { return tessellation_; }
  const IntrinsicTriangulation& intrinsic() const { return intrinsic_; }
  double timeStep() const { return timeStep_; }

  /** result[i][k] = distance from sources[i] to targets[i][k], on `threads` threads (the same
   *  result for any count). `progress` (fraction of the sources done) is called from the
   *  calling thread; returning false stops and gives an empty result. Throws InputError for
   *  invalid points, a target not connected to its source, or a thread count below 1. */
  std::vector<std::vector<double>> distancesFromEach(std::span<const SurfacePoint> sources,
                                                     const std::vector<std::vector<SurfacePoint>>& targets, int threads,
                                                     const std::function<bool(double)>& progress = {}) const;

  /** Sources per pass through the factors: enough to turn the solves into matrix products,
   *  few enough that a block's heat and potentials stay in cache-friendly sizes. */
  static constexpr int kBlock = 32;

  struct Query;

private:
  std::vector<Query> locate(std::span<const SurfacePoint> sources,
                            const std::vector<std::vector<SurfacePoint>>& targets) const;
  void solveBlock(const std::vector<Query>& queries, std::span<const int> block, HeatSystem::Scratch& scratch,
                  std::vector<std::vector<double>>& out) const;

  const LimitSurface* surface_;
  LimitTessellation tessellation_;
  IntrinsicTriangulation intrinsic_;
  double timeStep_ = 0;
  std::vector<std::unique_ptr<HeatSystem>> pieces_;  ///< one per connected piece of the surface
  std::vector<int> pieceOf_;                         ///< per tessellation vertex
};

}  // namespace cw::core
