#pragma once
#include "core/library/library_curve.h"

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace cw::core {

/** The rest state of a library curve for the elastic-curve solver: a planar polyline whose
 *  vertices lie on the spline and whose edges all have the same length, so the samples are
 *  equally spaced in the polyline's arc length. Vertices are in the curve's frame (y up). */
struct RestState {
  bool closed = false;
  std::vector<Eigen::Vector2d> points;  ///< n vertices; a closed curve does not repeat the first
  std::vector<double> parameters;       ///< spline parameter of each vertex (see SplineShape)
  /** Edge i runs from vertex i to i+1 (wrapping to 0 when closed): n-1 edges open, n closed. */
  std::vector<double> edgeLengths;
  /** Signed turning angle at each vertex in (-pi, pi], positive to the left (counter-clockwise):
   *  the angle from the incoming to the outgoing edge. The two ends of an open curve have none
   *  and hold 0. */
  std::vector<double> turningAngles;

  int vertexCount() const { return static_cast<int>(points.size()); }
  double length() const;
  /** Discrete rest curvature at a vertex for the bending energy: the curvature binormal's
   *  magnitude 2 tan(phi / 2) (Bergou et al. 2008, eq. 2 of the paper), signed like phi. */
  double curvatureBinormal(int vertex) const;
};

/** Samples a parametric curve f(t), t in [0, tEnd], with derivative df, into `count` vertices
 *  with equal edge lengths (the first at t = 0; for an open curve the last at t = tEnd; a
 *  closed curve's last edge returns to the first vertex). Starts from equal arc length and
 *  solves for equal chords (to 1e-12 relative). `pieces` is the number of natural pieces of f
 *  (spline segments), used to resolve it finely enough. Throws InputError for a degenerate
 *  curve or one that cannot be split into equal edges. */
RestState sampleEqualEdges(const std::function<Eigen::Vector2d(double)>& f,
                           const std::function<Eigen::Vector2d(double)>& df, double tEnd, int pieces, bool closed,
                           int count);

/** Samples a library curve with its own sample count. Throws InputError naming the curve when
 *  it is incomplete or has zero length. */
RestState sampleRestState(const LibraryCurve& curve);
/** The same with another vertex count (thumbnails, previews). */
RestState sampleRestState(const LibraryCurve& curve, int count);

/** Signed turning angles of a polyline (see RestState::turningAngles). */
std::vector<double> turningAngles(const std::vector<Eigen::Vector2d>& points, bool closed);

}  // namespace cw::core
