#pragma once
#include "core/surface/surface_point.h"

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace cw::core {

/** The undeformed state of an elastic curve, taken from a planar polyline (seed paper, section
 *  3.2): rest edge lengths |e_i| and the signed rest curvature at each vertex,
 *  kappa_i = 2 (e_{i-1} x e_i)_z / (|e_{i-1}| |e_i| + e_{i-1} . e_i), i.e. 2 tan(phi_i / 2) with
 *  phi_i the turning angle, positive for a counter-clockwise turn. Edge i runs from vertex i to
 *  vertex i + 1 (to vertex 0 for the closing edge of a closed curve). Open curves carry no
 *  curvature at their two end vertices (the entries are 0 and unused). */
struct RestShape {
  bool closed = false;
  std::vector<double> edgeLengths;  ///< n - 1 entries (open) or n (closed)
  std::vector<double> curvatures;   ///< n entries
  std::vector<double> arcLength;    ///< arc length at each vertex, arcLength[0] = 0; n entries
  double length = 0.0;              ///< total rest length (including the closing edge)

  int vertexCount() const { return static_cast<int>(curvatures.size()); }
  int edgeCount() const { return static_cast<int>(edgeLengths.size()); }
  /** Vertices of edge e: e and e + 1 (mod n for a closed curve). */
  int edgeStart(int e) const { return e; }
  int edgeEnd(int e) const { return e + 1 == vertexCount() ? 0 : e + 1; }
  /** Voronoi length at vertex i, (|e_{i-1}| + |e_i|) / 2 (one-sided at open ends). */
  double voronoiLength(int i) const;
  bool operator==(const RestShape&) const = default;
};

/** Builds the rest state. Throws InputError (naming the vertex or edge) for fewer than 3
 *  vertices, a non-finite coordinate, a zero-length edge (shorter than 1e-12 of the polyline's
 *  extent, so a closed polyline must not repeat its first point at the end) or a reversal
 *  (two consecutive edges pointing in opposite directions, infinite curvature). */
RestShape makeRestShape(const std::vector<Eigen::Vector2d>& polyline, bool closed);

/** The rest state from its edge lengths and vertex curvatures (as stored in project files).
 *  Throws InputError for fewer than 3 vertices, mismatched sizes, or a non-finite or
 *  non-positive length or non-finite curvature. */
RestShape makeRestShape(const std::vector<double>& edgeLengths, const std::vector<double>& curvatures, bool closed);

/** A position along a curve in rest arc length, t in [0, length]: the edge holding it and the
 *  weight of the edge's end vertex, c(t) = (1 - w) c_a + w c_b. Arc length is measured on the
 *  rest state (material coordinate), so a point keeps its place on the curve while the curve
 *  deforms or scales. On a closed curve t = length is the start again. */
struct CurveLocation {
  int edge = 0;
  double weight = 0.0;
};
CurveLocation locateOnCurve(const RestShape& rest, double t);

/** An elastic curve embedded in the surface: one SurfacePoint per rest vertex, the isotropic
 *  scale s (a degree of freedom: the stretching energy compares edges with s |e_i|), and an
 *  optional target scale for the scale energy (eq. 9). */
struct EmbeddedCurve {
  RestShape rest;
  std::vector<SurfacePoint> points;
  double scale = 1.0;
  std::optional<double> targetScale;
  bool operator==(const EmbeddedCurve&) const = default;
};

}  // namespace cw::core
