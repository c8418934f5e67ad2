#pragma once

namespace cw::core {

/** A point of the limit surface: base triangle `face` of the control mesh and barycentric
 *  (u, v) in it (corner 0 at (0,0), corner 1 at (1,0), corner 2 at (0,1); u, v >= 0, u + v <= 1). */
struct SurfacePoint {
  int face = -1;
  double u = 0.0;
  double v = 0.0;
  bool operator==(const SurfacePoint&) const = default;
};

}  // namespace cw::core
