#include "core/library/curve_sampling.h"

#include "core/util/input_error.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace cw::core {
namespace {

using Eigen::Vector2d;

double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/** The curve tabulated by arc length (many entries per sample), for the starting guess. */
struct Table {
  std::vector<double> t;
  std::vector<Vector2d> p;
  double length = 0;
};

Table tabulate(const std::function<Vector2d(double)>& f, double tEnd, int pieces, int count) {
  // First pass: the length of each piece, so the second can place steps by arc length.
  constexpr int kCoarse = 64;
  std::vector<double> pieceLength(static_cast<std::size_t>(pieces), 0.0);
  const double dt = tEnd / pieces;
  double total = 0;
  for (int k = 0; k < pieces; ++k) {
    Vector2d prev = f(k * dt);
    for (int s = 1; s <= kCoarse; ++s) {
      const Vector2d q = f((k + static_cast<double>(s) / kCoarse) * dt);
      pieceLength[static_cast<std::size_t>(k)] += (q - prev).norm();
      prev = q;
    }
    total += pieceLength[static_cast<std::size_t>(k)];
  }
  Table tab;
  if (!(total > 0) || !std::isfinite(total)) return tab;
  const double step = total / (8.0 * count);
  tab.t.push_back(0.0);
  tab.p.push_back(f(0.0));
  for (int k = 0; k < pieces; ++k) {
    const int steps = std::clamp(static_cast<int>(std::ceil(pieceLength[static_cast<std::size_t>(k)] / step)), 8, 1 << 16);
    for (int s = 1; s <= steps; ++s) {
      const double t = (k + static_cast<double>(s) / steps) * dt;
      tab.t.push_back(t);
      tab.p.push_back(f(t));
      tab.length += (tab.p.back() - tab.p[tab.p.size() - 2]).norm();
    }
  }
  tab.t.back() = tEnd;
  return tab;
}

/** Parameter at arc length `target` along the table (linear between entries). */
double parameterAtLength(const Table& tab, const std::vector<double>& cumulative, double target) {
  const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), target);
  if (it == cumulative.begin()) return tab.t.front();
  if (it == cumulative.end()) return tab.t.back();
  const std::size_t j = static_cast<std::size_t>(it - cumulative.begin());
  const double span = cumulative[j] - cumulative[j - 1];
  const double w = span > 0 ? (target - cumulative[j - 1]) / span : 0.0;
  return tab.t[j - 1] + w * (tab.t[j] - tab.t[j - 1]);
}

/** Least squares on the equal-edge equations |f(t[i+1]) - f(t[i])| - h = 0 with Marquardt's
 *  damping: slower than the plain Newton step but it cannot be stopped by a singular step.
 *  t[0] and t.back() stay fixed. Returns true when every edge is h to 1e-14 relative; stops
 *  earlier when no step improves any more (rounding), leaving the best point found. */
bool levenbergMarquardt(const std::function<Vector2d(double)>& f, const std::function<Vector2d(double)>& df,
                        std::vector<double>& t, double& h) {
  const int E = static_cast<int>(t.size()) - 1;  // edges; unknowns t[1..E-1] and h
  auto residuals = [&](const std::vector<double>& tt, double hh, Eigen::VectorXd& r, std::vector<Vector2d>& p) {
    p.resize(tt.size());
    for (std::size_t i = 0; i < tt.size(); ++i) p[i] = f(tt[i]);
    r.resize(E);
    for (int i = 0; i < E; ++i) r(i) = (p[static_cast<std::size_t>(i + 1)] - p[static_cast<std::size_t>(i)]).norm() - hh;
  };
  Eigen::VectorXd r, rTrial;
  std::vector<Vector2d> p, pTrial;
  residuals(t, h, r, p);
  double lambda = 1e-3;
  for (int it = 0; it < 500; ++it) {
    if (r.cwiseAbs().maxCoeff() <= 1e-14 * h) return true;
    std::vector<Eigen::Triplet<double>> entries;
    for (int i = 0; i < E; ++i) {
      const Vector2d e = p[static_cast<std::size_t>(i + 1)] - p[static_cast<std::size_t>(i)];
      const Vector2d u = e / std::max(e.norm(), 1e-300);
      if (i >= 1) entries.emplace_back(i, i - 1, -u.dot(df(t[static_cast<std::size_t>(i)])));
      if (i + 1 <= E - 1) entries.emplace_back(i, i, u.dot(df(t[static_cast<std::size_t>(i + 1)])));
      entries.emplace_back(i, E - 1, -1.0);
    }
    Eigen::SparseMatrix<double> J(E, E);
    J.setFromTriplets(entries.begin(), entries.end());
    const Eigen::SparseMatrix<double> JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      Eigen::SparseMatrix<double> A = JtJ;
      for (int k = 0; k < E; ++k) A.coeffRef(k, k) += lambda * (JtJ.coeff(k, k) + 1e-12);
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
      if (solver.info() != Eigen::Success) {
        lambda *= 10;
        continue;
      }
      const Eigen::VectorXd step = solver.solve(-g);
      std::vector<double> trial = t;
      for (int k = 1; k < E; ++k) trial[static_cast<std::size_t>(k)] += step(k - 1);
      bool ordered = step.allFinite();
      for (int k = 0; k < E && ordered; ++k) ordered = trial[static_cast<std::size_t>(k + 1)] > trial[static_cast<std::size_t>(k)];
      const double hTrial = h + step(E - 1);
      if (ordered && hTrial > 0) {
        residuals(trial, hTrial, rTrial, pTrial);
        if (rTrial.squaredNorm() < r.squaredNorm()) {
          t = std::move(trial);
          h = hTrial;
          r = rTrial;
          p = pTrial;
          lambda = std::max(lambda / 3, 1e-12);
          improved = true;
          break;
        }
      }
      lambda *= 4;
    }
    if (!improved) return false;
  }
  return r.cwiseAbs().maxCoeff() <= 1e-14 * h;
}

}  // namespace

double RestState::length() const { return std::accumulate(edgeLengths.begin(), edgeLengths.end(), 0.0); }

double RestState::curvatureBinormal(int vertex) const {
  return 2.0 * std::tan(0.5 * turningAngles.at(static_cast<std::size_t>(vertex)));
}

std::vector<double> turningAngles(const std::vector<Vector2d>& points, bool closed) {
  const std::size_t n = points.size();
  std::vector<double> angles(n, 0.0);
  if (n < 3) return angles;
  for (std::size_t i = 0; i < n; ++i) {
    if (!closed && (i == 0 || i + 1 == n)) continue;
    const Vector2d in = points[i] - points[(i + n - 1) % n];
    const Vector2d out = points[(i + 1) % n] - points[i];
    angles[i] = std::atan2(cross(in, out), in.dot(out));
  }
  return angles;
}

RestState sampleEqualEdges(const std::function<Vector2d(double)>& f, const std::function<Vector2d(double)>& df,
                           double tEnd, int pieces, bool closed, int count) {
  const int minimum = closed ? 3 : 2;
  if (count < minimum)
    throw InputError("cannot sample " + std::string(closed ? "a closed" : "an open") + " curve into " +
                     std::to_string(count) + " vertices (at least " + std::to_string(minimum) + ")");
  if (!(tEnd > 0) || pieces < 1) throw InputError("cannot sample an empty curve");
  const Table tab = tabulate(f, tEnd, pieces, count);
  if (!(tab.length > 0)) throw InputError("the curve has zero length (all its points coincide)");

  // Vertices t[0] = 0 < t[1] < ... < t[edges] = tEnd (a closed curve's last one is its first
  // again). Start from equal spline arc length, then Newton on the edge equations
  // |f(t[i+1]) - f(t[i])| = h for the inner parameters and h. Each equation couples two
  // neighbours, so the linear system is bidiagonal plus the h column and solves in O(n).
  const int edges = closed ? count : count - 1;
  std::vector<double> cumulative(tab.t.size(), 0.0);
  for (std::size_t j = 1; j < tab.t.size(); ++j) cumulative[j] = cumulative[j - 1] + (tab.p[j] - tab.p[j - 1]).norm();
  std::vector<double> t(static_cast<std::size_t>(edges) + 1);
  for (int i = 0; i <= edges; ++i) t[static_cast<std::size_t>(i)] = parameterAtLength(tab, cumulative, tab.length * i / edges);
  t.front() = 0.0;
  t.back() = tEnd;

  const std::size_t E = static_cast<std::size_t>(edges);
  std::vector<Vector2d> p(E + 1), dp(E + 1);
  std::vector<double> d(E), a(E), b(E);
  auto evaluate = [&](const std::vector<double>& tt) {
    for (std::size_t i = 0; i <= E; ++i) p[i] = f(tt[i]);
    for (std::size_t i = 0; i < E; ++i) d[i] = (p[i + 1] - p[i]).norm();
  };
  auto worst = [&](double h) {
    double w = 0;
    for (std::size_t i = 0; i < E; ++i) w = std::max(w, std::abs(d[i] - h));
    return w;
  };
  evaluate(t);
  double h = std::accumulate(d.begin(), d.end(), 0.0) / edges;
  bool converged = false;
  std::vector<double> alpha(E + 1), beta(E + 1), trial(E + 1);
  for (int it = 0; it < 100; ++it) {
    const double err = worst(h);
    if (err <= 1e-14 * h) {
      converged = true;
      break;
    }
    for (std::size_t i = 0; i <= E; ++i) dp[i] = df(t[i]);
    for (std::size_t i = 0; i < E; ++i) {
      const Vector2d u = (p[i + 1] - p[i]) / std::max(d[i], 1e-300);
      a[i] = -u.dot(dp[i]);
      b[i] = u.dot(dp[i + 1]);
    }
    // a_i dt_i + b_i dt_{i+1} - dh = h - d_i with dt_0 = dt_E = 0: dt_i = alpha_i + beta_i dh.
    alpha[0] = beta[0] = 0;
    bool ok = true;
    for (std::size_t i = 0; i + 1 < E; ++i) {
      if (std::abs(b[i]) < 1e-300) ok = false;
      alpha[i + 1] = (h - d[i] - a[i] * alpha[i]) / b[i];
      beta[i + 1] = (1.0 - a[i] * beta[i]) / b[i];
    }
    const double denom = a[E - 1] * beta[E - 1] - 1.0;
    const double dh = (h - d[E - 1] - a[E - 1] * alpha[E - 1]) / denom;
    if (!ok || !std::isfinite(dh)) break;
    // Damped step: keep the vertices in order along the curve and the residual falling.
    double step = 1.0;
    bool accepted = false;
    for (int halving = 0; halving < 40 && !accepted; ++halving, step *= 0.5) {
      trial = t;
      bool ordered = true;
      for (std::size_t i = 1; i < E; ++i) trial[i] = t[i] + step * (alpha[i] + beta[i] * dh);
      for (std::size_t i = 0; i < E && ordered; ++i) ordered = trial[i + 1] > trial[i];
      if (!ordered) continue;
      const std::vector<double> dOld = d;
      const std::vector<Vector2d> pOld = p;
      evaluate(trial);
      const double hTrial = h + step * dh;
      if (worst(hTrial) < err) {
        t = trial;
        h = hTrial;
        accepted = true;
      } else {
        d = dOld;
        p = pOld;
      }
    }
    if (!accepted) break;
  }
  // Newton stalls where a chord's length barely depends on its end (sharp tips); then
  // Levenberg-Marquardt on the same equations takes over from where Newton got.
  if (!converged && worst(h) > 1e-12 * h) levenbergMarquardt(f, df, t, h);
  evaluate(t);
  if (worst(h) > 1e-12 * h) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < E; ++i)
      if (std::abs(d[i] - h) > std::abs(d[bad] - h)) bad = i;
    // Said as a designer sees the curve: where along it, and what to do about it.
    const int along = static_cast<int>(std::lround(100.0 * std::clamp(t[bad] / tEnd, 0.0, 1.0)));
    throw InputError("it cannot be sampled as " + std::to_string(count) + " equal steps: about " +
                     std::to_string(along) +
                     "% of the way along, it turns back on itself within one step (a sharp tip or a small loop); "
                     "smooth it there, or use fewer samples");
  }
  std::vector<Vector2d> bestP(p.begin(), p.end());
  std::vector<double> bestT(t.begin(), t.end());
  if (closed) {
    bestP.pop_back();
    bestT.pop_back();
  }

  RestState r;
  r.closed = closed;
  r.points = std::move(bestP);
  r.parameters = std::move(bestT);
  for (const Vector2d& p : r.points)
    if (!p.allFinite()) throw InputError("the curve evaluates to a non-finite point");
  const std::size_t n = r.points.size();
  for (std::size_t i = 0; i + 1 < n; ++i) r.edgeLengths.push_back((r.points[i + 1] - r.points[i]).norm());
  if (closed) r.edgeLengths.push_back((r.points.front() - r.points.back()).norm());
  r.turningAngles = turningAngles(r.points, closed);
  return r;
}

RestState sampleRestState(const LibraryCurve& curve) { return sampleRestState(curve, curve.sampleCount); }

RestState sampleRestState(const LibraryCurve& curve, int count) {
  const SplineShape shape(curve);  // throws for an incomplete curve
  try {
    return sampleEqualEdges([&shape](double t) { return shape.point(t); },
                            [&shape](double t) { return shape.tangent(t); }, shape.segmentCount(),
                            shape.segmentCount(), curve.closed, count);
  } catch (const InputError& e) {
    throw InputError("curve '" + curve.name + "': " + e.what());
  }
}

}  // namespace cw::core
