#pragma once
#include "core/solver/energies/energies.h"

namespace cw::core::energy {

/** Which closest-point case the distance between two segments falls in. */
enum class DistanceCase { PointPoint, PointEdge, EdgeEdge };

/** Squared distance between segments (p0, p1) and (q0, q1), and, when `d` is given, its exact
 *  gradient and Hessian with respect to (p0, p1, q0, q1) for the case that is closest. The
 *  function is C1 across cases. Nearly parallel edges (sin^2 of the angle below 1e-10) use the
 *  nearest endpoint-to-segment distance instead of the ill-conditioned line-line formula, which
 *  differs from the true distance by at most 1e-5 of the overlap length. Both segments must have
 *  positive length. */
double segmentDistanceSquared(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0, const Vector3d& q1,
                              Derivatives<12>* d, DistanceCase* which = nullptr);

/** Squared distance from point x to segment (a, b) with derivatives in (x, a, b). */
double pointSegmentDistanceSquared(const Vector3d& x, const Vector3d& a, const Vector3d& b, Derivatives<9>* d,
                                   DistanceCase* which = nullptr);

}  // namespace cw::core::energy
