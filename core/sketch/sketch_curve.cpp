#include "core/sketch/sketch_curve.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace cw::core {
namespace {

constexpr int kDegree = 3;
/** Gauss-Legendre on [0, 1] with four points: exact for the degree-6 products of the Gram
 *  matrix of order 0. */
constexpr std::array<double, 4> kGaussX = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                          0.9305681557970263};
constexpr std::array<double, 4> kGaussW = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                          0.1739274225687269};
/** Sub-intervals per span for the arc-length and bending quadratures (curvature is not
 *  polynomial, so a few pieces per span). */
constexpr int kQuadraturePiecesPerSpan = 4;
constexpr int kClosestSamplesPerSpan = 12;
constexpr int kClosestNewtonSteps = 12;

/** Knot k of the clamped uniform vector with m spans. */
double clampedKnot(int k, int m) { return std::clamp(k - kDegree, 0, m); }

/** The clamped basis functions and their derivatives on span s (NURBS Book, A2.3). */
BasisRow clampedBasis(int count, double t, int derivative) {
  const int m = count - kDegree;
  const int s = std::clamp(static_cast<int>(std::floor(t)), 0, m - 1);
  const int I = s + kDegree;  // knot span index in the knot vector
  double ndu[4][4], left[4], right[4];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= kDegree; ++j) {
    left[j] = t - clampedKnot(I + 1 - j, m);
    right[j] = clampedKnot(I + j, m) - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  BasisRow row;
  for (int j = 0; j <= kDegree; ++j) row.index[j] = s + j;
  if (derivative == 0) {
    for (int j = 0; j <= kDegree; ++j) row.weight[j] = ndu[j][kDegree];
    return row;
  }
  double a[2][4] = {};
  for (int r = 0; r <= kDegree; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    double d = 0.0;
    for (int k = 1; k <= derivative; ++k) {
      d = 0.0;
      const int rk = r - k, pk = kDegree - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : kDegree - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      std::swap(s1, s2);
    }
    row.weight[r] = d * (derivative == 2 ? kDegree * (kDegree - 1) : kDegree);
  }
  return row;
}

/** The uniform periodic basis on span floor(t): control points j..j+3 (mod n). */
BasisRow periodicBasis(int count, double t, int derivative) {
  const double f = std::floor(t);
  const double u = t - f;
  const int j = static_cast<int>(((static_cast<long long>(f) % count) + count) % count);
  BasisRow row;
  for (int k = 0; k < 4; ++k) row.index[k] = (j + k) % count;
  const double v = 1.0 - u;
  if (derivative == 0)
    row.weight = {v * v * v / 6.0, (3 * u * u * u - 6 * u * u + 4) / 6.0, (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6.0,
                  u * u * u / 6.0};
  else if (derivative == 1)
    row.weight = {-v * v / 2.0, (3 * u * u - 4 * u) / 2.0, (-3 * u * u + 2 * u + 1) / 2.0, u * u / 2.0};
  else
    row.weight = {v, 3 * u - 2, 1 - 3 * u, u};
  return row;
}

/** Gauss quadrature of f(t) over [a, b] split into pieces at every quarter span. */
template <class F>
double integrate(double a, double b, F&& f) {
  if (b <= a) return 0.0;
  const int pieces = std::max(1, static_cast<int>(std::ceil((b - a) * kQuadraturePiecesPerSpan)));
  const double h = (b - a) / pieces;
  double sum = 0.0;
  for (int p = 0; p < pieces; ++p)
    for (int q = 0; q < 4; ++q) sum += kGaussW[q] * h * f(a + (p + kGaussX[q]) * h);
  return sum;
}

}  // namespace

double SketchCurve::normalised(double t) const {
  const double end = parameterEnd();
  if (!closed) return std::clamp(t, 0.0, end);
  const double w = std::fmod(t, end);
  return w < 0 ? w + end : w;
}

BasisRow basisAt(int count, bool closed, double t, int derivative) {
  return closed ? periodicBasis(count, t, derivative) : clampedBasis(count, t, derivative);
}

std::array<double, 2> supportOf(int count, bool closed, int i) {
  if (closed) return {static_cast<double>(i - 3), static_cast<double>(i + 1)};
  const int m = count - kDegree;
  return {clampedKnot(i, m), clampedKnot(i + 4, m)};
}

Eigen::Vector3d SketchCurve::point(double t) const { return derivative(t, 0); }

Eigen::Vector3d SketchCurve::derivative(double t, int order) const {
  const BasisRow row = basisAt(count(), closed, normalised(t), order);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) p += row.weight[k] * control[row.index[k]];
  return p;
}

Eigen::MatrixXd derivativeGram(int count, bool closed, int derivative) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(count, count);
  const int spans = closed ? count : count - kDegree;
  for (int s = 0; s < spans; ++s)
    for (int q = 0; q < 4; ++q) {
      const BasisRow row = basisAt(count, closed, s + kGaussX[q], derivative);
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) g(row.index[a], row.index[b]) += kGaussW[q] * row.weight[a] * row.weight[b];
    }
  return g;
}

std::vector<Eigen::Vector3d> sampleCurve(const SketchCurve& curve, int perSpan) {
  const int n = curve.spans() * perSpan;
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k < n; ++k) out.push_back(curve.point(static_cast<double>(k) / perSpan));
  if (!curve.closed) out.push_back(curve.point(curve.parameterEnd()));
  return out;
}

SketchCurve refinedCurve(const SketchCurve& curve) {
  // The finer space contains the curve: interpolating it at four points per new span (more
  // than the unknowns) reproduces it exactly.
  SketchCurve fine;
  fine.closed = curve.closed;
  const int spans = 2 * curve.spans();
  const int count = curve.closed ? spans : spans + kDegree;
  const int samples = 4 * spans + 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(samples, count);
  Eigen::MatrixXd b(samples, 3);
  for (int k = 0; k < samples; ++k) {
    const double s = spans * static_cast<double>(k) / (curve.closed ? samples : samples - 1);
    const BasisRow row = basisAt(count, curve.closed, s, 0);
    for (int j = 0; j < 4; ++j) a(k, row.index[j]) += row.weight[j];
    b.row(k) = curve.point(s / 2).transpose();
  }
  const Eigen::MatrixXd x = a.colPivHouseholderQr().solve(b);
  fine.control.resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) fine.control[static_cast<std::size_t>(i)] = x.row(i).transpose();
  return fine;
}

double bendingEnergy(const SketchCurve& curve, double t0, double t1) {
  return integrate(t0, t1, [&](double t) {
    const Eigen::Vector3d d1 = curve.derivative(t, 1), d2 = curve.derivative(t, 2);
    const double speed = d1.norm();
    if (speed < 1e-14) return 0.0;  // a corner's triple control point: no tangent there
    return d1.cross(d2).squaredNorm() / std::pow(speed, 5);
  });
}

double arcLength(const SketchCurve& curve, double t0, double t1) {
  return integrate(t0, t1, [&](double t) { return curve.derivative(t, 1).norm(); });
}

CurveClosest closestOnCurve(const SketchCurve& curve, const Eigen::Vector3d& p) {
  const int n = curve.spans() * kClosestSamplesPerSpan;
  CurveClosest best{0, (curve.point(0) - p).norm()};
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / kClosestSamplesPerSpan;
    const double d = (curve.point(t) - p).norm();
    if (d < best.distance) best = {t, d};
  }
  // Newton on (c(t) - p) . c'(t) = 0 inside the bracket of the best sample.
  const double h = 1.0 / kClosestSamplesPerSpan;
  const double lo = best.t - h, hi = best.t + h;
  double t = best.t;
  for (int it = 0; it < kClosestNewtonSteps; ++it) {
    const Eigen::Vector3d r = curve.point(t) - p, d1 = curve.derivative(t, 1), d2 = curve.derivative(t, 2);
    const double g = r.dot(d1), H = d1.squaredNorm() + r.dot(d2);
    if (H <= 0) break;
    const double next = std::clamp(t - g / H, curve.closed ? lo : std::max(lo, 0.0),
                                   curve.closed ? hi : std::min(hi, curve.parameterEnd()));
    if (std::abs(next - t) < 1e-15) break;
    t = next;
  }
  const double d = (curve.point(t) - p).norm();
  if (d < best.distance) best = {curve.normalised(t), d};
  return best;
}

}  // namespace cw::core
