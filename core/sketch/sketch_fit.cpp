#include "core/sketch/sketch_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace cw::core {
namespace {

/** A small multiple of the control points' own Gram matrix keeps a displacement's energy
 *  positive definite where its order alone leaves a free motion (a shift along the curve). */
constexpr double kDisplacementRidge = 1e-6;
/** A constrained solve is accepted when it meets its constraints to this, relative to the
 *  curve's size (the connection tolerance is far looser). */
constexpr double kConstraintResidual = 1e-10;
/** A target row whose free weights are all below this reaches nothing. */
constexpr double kUnreachableWeight = 1e-12;

double controlSize(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d lo = pts.front(), hi = pts.front();
  for (const Eigen::Vector3d& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return std::max((hi - lo).norm(), 1e-300);
}

/** Solves [H C^T; C 0] [x; l] = [g; d] for three right-hand sides; nothing when singular or
 *  when the constraints are not met to `tolerance`. */
std::optional<Eigen::MatrixXd> solveKkt(const Eigen::MatrixXd& h, const Eigen::MatrixXd& g, const Eigen::MatrixXd& c,
                                        const Eigen::MatrixXd& d, double tolerance) {
  const Eigen::Index n = h.rows(), r = c.rows();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n + r, n + r);
  k.topLeftCorner(n, n) = h;
  k.bottomLeftCorner(r, n) = c;
  k.topRightCorner(n, r) = c.transpose();
  Eigen::MatrixXd rhs(n + r, 3);
  rhs.topRows(n) = g;
  rhs.bottomRows(r) = d;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(k);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::MatrixXd sol = lu.solve(rhs);
  const Eigen::MatrixXd x = sol.topRows(n);
  if (!x.allFinite()) return std::nullopt;
  if (r > 0 && (c * x - d).cwiseAbs().maxCoeff() > tolerance) return std::nullopt;
  return x;
}

void addRow(Eigen::MatrixXd& m, Eigen::Index row, const BasisRow& basis, const std::vector<int>* column = nullptr) {
  for (int k = 0; k < 4; ++k) {
    const int col = column ? (*column)[static_cast<std::size_t>(basis.index[k])] : basis.index[k];
    if (col >= 0) m(row, col) += basis.weight[k];
  }
}

}  // namespace

std::optional<SketchCurve> solveCurveFit(const CurveFitProblem& p) {
  const int n = p.count;
  Eigen::MatrixXd h = p.fairness * derivativeGram(n, p.closed, 2);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, 3);
  for (std::size_t k = 0; k < p.params.size(); ++k) {
    const BasisRow row = basisAt(n, p.closed, p.params[k], 0);
    for (int a = 0; a < 4; ++a) {
      g.row(row.index[a]) += p.weights[k] * row.weight[a] * p.points[k].transpose();
      for (int b = 0; b < 4; ++b) h(row.index[a], row.index[b]) += p.weights[k] * row.weight[a] * row.weight[b];
    }
  }
  const Eigen::Index rows = static_cast<Eigen::Index>(p.constraints.size());
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(rows, n), d = Eigen::MatrixXd::Zero(rows, 3);
  Eigen::Index r = 0;
  for (const PointConstraint& pc : p.constraints) {
    addRow(c, r, basisAt(n, p.closed, pc.t, 0));
    d.row(r++) = pc.point.transpose();
  }
  const double size = controlSize(p.points);
  auto x = solveKkt(h, g, c, d, kConstraintResidual * size);
  if (!x) return std::nullopt;
  SketchCurve curve;
  curve.closed = p.closed;
  for (int i = 0; i < n; ++i) curve.control.push_back(x->row(i).transpose());
  return curve;
}

std::optional<SketchCurve> displaceCurve(const SketchCurve& curve, const std::vector<bool>& free,
                                         const std::vector<PointConstraint>& targets, DisplacementOrder order) {
  const int n = curve.count();
  std::vector<int> column(static_cast<std::size_t>(n), -1);
  int k = 0;
  for (int i = 0; i < n; ++i)
    if (free[static_cast<std::size_t>(i)]) column[static_cast<std::size_t>(i)] = k++;
  const double size = controlSize(curve.control);
  // One row per distinct parameter; a target no free control point reaches must already hold.
  std::vector<PointConstraint> moving;
  bool anyChange = false;
  for (const PointConstraint& t : targets) {
    const bool met = (t.point - curve.point(t.t)).norm() <= kConstraintResidual * size;
    anyChange = anyChange || !met;
    const BasisRow row = basisAt(n, curve.closed, curve.normalised(t.t), 0);
    double reach = 0;
    for (int a = 0; a < 4; ++a)
      if (column[static_cast<std::size_t>(row.index[a])] >= 0) reach = std::max(reach, std::abs(row.weight[a]));
    if (reach < kUnreachableWeight) {
      if (!met) return std::nullopt;
      continue;
    }
    auto same = std::find_if(moving.begin(), moving.end(), [&](const PointConstraint& o) {
      return std::abs(curve.normalised(o.t) - curve.normalised(t.t)) < 1e-12;
    });
    if (same == moving.end()) moving.push_back(t);
    else if ((same->point - t.point).norm() > kConstraintResidual * size) return std::nullopt;
  }
  if (!anyChange) return curve;
  if (k == 0) return std::nullopt;
  const Eigen::MatrixXd energy = derivativeGram(n, curve.closed, static_cast<int>(order));
  const Eigen::MatrixXd mass = derivativeGram(n, curve.closed, 0);
  Eigen::MatrixXd h(k, k), m(k, k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (column[static_cast<std::size_t>(i)] >= 0 && column[static_cast<std::size_t>(j)] >= 0) {
        h(column[static_cast<std::size_t>(i)], column[static_cast<std::size_t>(j)]) = energy(i, j);
        m(column[static_cast<std::size_t>(i)], column[static_cast<std::size_t>(j)]) = mass(i, j);
      }
  h += kDisplacementRidge * (h.trace() / std::max(m.trace(), 1e-300)) * m;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(moving.size()), k);
  Eigen::MatrixXd d(static_cast<Eigen::Index>(moving.size()), 3);
  for (std::size_t r = 0; r < moving.size(); ++r) {
    const auto row = static_cast<Eigen::Index>(r);
    addRow(c, row, basisAt(n, curve.closed, curve.normalised(moving[r].t), 0), &column);
    d.row(row) = (moving[r].point - curve.point(moving[r].t)).transpose();
  }
  auto x = solveKkt(h, Eigen::MatrixXd::Zero(k, 3), c, d, kConstraintResidual * size);
  if (!x) return std::nullopt;
  SketchCurve out = curve;
  for (int i = 0; i < n; ++i)
    if (column[static_cast<std::size_t>(i)] >= 0)
      out.control[static_cast<std::size_t>(i)] += x->row(column[static_cast<std::size_t>(i)]).transpose();
  return out;
}

std::vector<bool> controlPointsInside(const SketchCurve& curve, double t0, double t1) {
  const int n = curve.count();
  std::vector<bool> free(static_cast<std::size_t>(n), false);
  const double period = curve.parameterEnd();
  for (int i = 0; i < n; ++i) {
    auto [lo, hi] = supportOf(n, curve.closed, i);
    if (!curve.closed) {
      free[static_cast<std::size_t>(i)] = lo >= t0 - 1e-12 && hi <= t1 + 1e-12;
      continue;
    }
    if (t1 - t0 >= period) {
      free[static_cast<std::size_t>(i)] = true;
      continue;
    }
    // Shift the support to start at or after t0 on the circle.
    const double shift = std::ceil((t0 - lo - 1e-12) / period) * period;
    lo += shift;
    hi += shift;
    free[static_cast<std::size_t>(i)] = hi <= t1 + 1e-12;
  }
  return free;
}

}  // namespace cw::core
