#pragma once
// Poisson-disk seeding of a packing by dart throwing with geodesic distances (seed paper 000_*,
// section 4.3: "we use dart throwing to place the curves").
#include "core/surface/geodesic_distance.h"

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace cw::core {

/** The tessellation's vertices on the mesh boundary (on an edge of one triangle only). */
std::vector<int> boundaryVertices(const LimitTessellation& t);

struct DartThrowingOptions {
  int count = 0;            ///< stop once this many points are placed; 0: until the surface is full
  std::uint64_t seed = 1;   ///< the same seed gives the same points
  /** Misses in a row after which the surface counts as full; 0 picks the default (2000, or 20
   *  per point placed if more). */
  int maxMisses = 0;
};

struct DartThrowingResult {
  std::vector<SurfacePoint> points;
  std::vector<double> sizes;  ///< the size at each point
  int attempts = 0;
  bool full = false;          ///< stopped because darts kept missing: as many as fit
  bool cancelled = false;     ///< stopped because `placed` returned false
};

/** Dart throwing on the tessellation of `geodesics`: candidates uniform by area (a triangle
 *  drawn by its area, a point uniform in it), accepted when its geodesic distance to every
 *  point placed before, minus half of that point's size, is at least half its own size (so two
 *  points are at least the mean of their sizes apart), and when it is at least half its size
 *  from every keep-out point and from the mesh boundary. `sizeAt` gives the size at a point
 *  (positive). Each accepted point costs one heat solve; a candidate is tested against the
 *  clearance field those solves leave at the tessellation's vertices, interpolated linearly in
 *  its triangle. `placed`, if given, hears the count after each accepted point and may return
 *  false to stop (the result is then marked cancelled). Deterministic for a seed. Throws InputError for a negative count or a size
 *  that is not positive. */
DartThrowingResult throwDarts(const GeodesicDistance& geodesics, const std::function<double(const SurfacePoint&)>& sizeAt,
                              std::span<const SurfacePoint> keepOut, const DartThrowingOptions& options,
                              const std::function<bool(int placed)>& placed = {});

}  // namespace cw::core
