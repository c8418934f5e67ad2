#pragma once
#include "core/surface/limit_surface.h"

#include <array>
#include <vector>

namespace cw::core {

/** An intrinsic triangulation of a tessellation: the same vertices, triangles given by their
 *  corners and edge lengths only (no positions), so edges can be flipped without moving off
 *  the surface. */
struct IntrinsicTriangulation {
  int vertexCount = 0;
  std::vector<std::array<int, 3>> triangles;     ///< counter-clockwise corners
  std::vector<std::array<double, 3>> lengths;    ///< lengths[f][k]: edge from corner k to corner k+1
  /** twin[3 f + k]: the half-edge on the other side of triangle f's edge k (-1 on a boundary). */
  std::vector<int> twin;
  double meanEdgeLength = 0;  ///< each edge once; the heat method's time step is its square
  int flips = 0;              ///< edges flipped to make it Delaunay
};

/** The intrinsic Delaunay triangulation of `t` (Fisher et al. 2006, as CGAL's heat method
 *  builds it): every interior edge whose two opposite angles' cotangents sum below zero is
 *  flipped until none is left, so all cotangent weights are non-negative. Faces with no area
 *  are first widened as CGAL does (every length grows by the smallest amount that restores the
 *  triangle inequality with a margin of 1e-4 of the shortest edge). Throws InputError when the
 *  tessellation is not an edge-manifold, consistently oriented mesh. */
IntrinsicTriangulation intrinsicDelaunay(const LimitTessellation& t);

/** A triangle laid out in the plane from its three edge lengths: corner 0 at the origin,
 *  corner 1 on the +x axis, corner 2 above it. */
struct PlanarTriangle {
  Eigen::Vector2d p[3];
  double area = 0;
  double cot[3] = {0, 0, 0};  ///< cotangent of the angle at each corner
};
PlanarTriangle layOut(const std::array<double, 3>& lengths);

}  // namespace cw::core
