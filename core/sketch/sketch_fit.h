#pragma once
// Variational fits of sketch curves (seed paper 001_*, sections 3.1 to 3.3): a curve close to
// drawn points and fair, passing exactly through given points; and the smallest change of a
// curve's shape that moves some of its points to new places.
#include "core/sketch/sketch_curve.h"

#include <optional>
#include <vector>

namespace cw::core {

/** The curve passes through `point` at parameter `t`. */
struct PointConstraint {
  double t = 0;
  Eigen::Vector3d point{0, 0, 0};
};

/** Minimise  sum_k w_k |c(t_k) - p_k|^2 + fairness * integral |c''(t)|^2 dt  over the control
 *  points, subject to the point constraints. */
struct CurveFitProblem {
  int count = kMinOpenControlPoints;
  bool closed = false;
  std::vector<double> params;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  double fairness = 0;
  std::vector<PointConstraint> constraints;
};

/** The solution, or nothing when the constraints cannot all hold (the constrained system is
 *  singular or its residual is not small). */
std::optional<SketchCurve> solveCurveFit(const CurveFitProblem& problem);

/** How a displacement spreads: order 1 minimises the change of the first derivative (a
 *  tent, a peak at the moved point), order 2 the change of the second (a smooth dent, the
 *  curve's shape details kept). */
enum class DisplacementOrder { First = 1, Second = 2 };

/** Moves only the control points marked free, as little as the order's energy allows, so the
 *  curve passes through every target. Nothing when a target lies where no free control
 *  point reaches or the targets contradict each other. */
std::optional<SketchCurve> displaceCurve(const SketchCurve& curve, const std::vector<bool>& free,
                                         const std::vector<PointConstraint>& targets,
                                         DisplacementOrder order = DisplacementOrder::Second);

/** The control points whose basis functions vanish outside [t0, t1] (on the circle for a
 *  closed curve, where t1 may exceed the period): changing only them keeps the rest. */
std::vector<bool> controlPointsInside(const SketchCurve& curve, double t0, double t1);

}  // namespace cw::core
