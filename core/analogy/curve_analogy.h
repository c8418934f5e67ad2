#pragma once
// Curve Analogies (Hertzmann, Oliver, Curless and Seitz, 2002; seed paper 002_*, section 3):
// an example pair A, A' (the same curve before and after a change, point for point) teaches a
// filter, and a target B becomes B' point by point, each point taking the offset A' - A of the
// example sample whose neighbourhood looks most like B's (and the B' built so far) after the
// best rigid alignment.
#include <Eigen/Core>
#include <vector>

namespace cw::core {

using Polyline2 = std::vector<Eigen::Vector2d>;

/** The widest neighbourhood half width accepted (a neighbourhood holds 2w + 1 samples). */
constexpr int kMaxHalfWidth = 1000;

struct AnalogyOptions {
  /** Arc-length sample spacing h, about a quarter of the example's feature size (0: the example
   *  A's own mean segment length). */
  double spacing = 0;
  int halfWidth = 4;     ///< w: a neighbourhood holds samples i - w .. i + w
  double kappa = 1;      ///< coherence: the successor of the last source wins within (1 + kappa) of the best
  double tangentWeight = 0.1;  ///< the tangent term's weight, relative to the point term (squared lengths over h^2)
  /** Reject alignments that turn the side of A its changes lie on (mostly: its left or its
   *  right) away from B's normal side, so that bumps stay bumps. B's normal side is its left,
   *  unless `targetNormals` gives it per point of B (a slice's surface normal in the slice's
   *  plane, which may lie on either side). */
  bool keepNormalSide = false;
  std::vector<Eigen::Vector2d> targetNormals;
};

struct AnalogyResult {
  Polyline2 target;          ///< B resampled
  Polyline2 filtered;        ///< B', sample for sample
  /** The example sample each B' sample copied its offset from (beyond the example's count:
   *  its mirror image's, with keepNormalSide). */
  std::vector<int> source;
};

/** Resamples a polyline by arc length at spacing h (its end kept), at least two points. */
Polyline2 resampleByArcLength(const Polyline2& line, double h);

/** B' from B by the analogy A : A'. A and A' must have the same number of points (their
 *  correspondence); each curve at least 2w + 1 samples after resampling. Throws InputError
 *  naming the problem otherwise. */
AnalogyResult applyCurveAnalogy(const Polyline2& a, const Polyline2& aPrime, const Polyline2& b,
                                const AnalogyOptions& options = {});

/** The polyline's length (the sum of its segments). */
double polylineLength(const Polyline2& line);

/** The sum of squared turning angles over the interior vertices: what a smoothing pair lowers. */
double turningEnergy(const Polyline2& line);

}  // namespace cw::core
