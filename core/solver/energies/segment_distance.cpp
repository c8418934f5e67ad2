#include "core/solver/energies/segment_distance.h"

#include "core/solver/energies/block_map.h"

#include <algorithm>
#include <cmath>

namespace cw::core::energy {
namespace {

using Eigen::Matrix3d;
const Matrix3d I3 = Matrix3d::Identity();

// |x - a|^2 minus its projection on the line through a, b; in (x, a, b).
double pointLine(const Vector3d& x, const Vector3d& a, const Vector3d& b, Derivatives<9>* d) {
  const Vector3d r = x - a, e = b - a;
  const double alpha = r.dot(e), beta = e.dot(e);
  const Vector3d w = r - (alpha / beta) * e;
  const double value = w.squaredNorm();
  if (!d) return value;
  const Vector3d gr = 2.0 * w, ge = -2.0 * (alpha / beta) * w;
  const Matrix3d A = 2.0 * (I3 - e * e.transpose() / beta);
  const Matrix3d B = -2.0 * (e * r.transpose() + alpha * I3) / beta + 4.0 * alpha * e * e.transpose() / (beta * beta);
  const Matrix3d C = -2.0 * r * r.transpose() / beta + 4.0 * alpha * (r * e.transpose() + e * r.transpose()) / (beta * beta) +
                     2.0 * alpha * alpha * I3 / (beta * beta) -
                     8.0 * alpha * alpha * e * e.transpose() / (beta * beta * beta);
  // r = x - a, e = b - a.
  d->gradient << gr, -gr - ge, ge;
  d->hessian.block<3, 3>(0, 0) = A;
  d->hessian.block<3, 3>(0, 3) = -A - B;
  d->hessian.block<3, 3>(0, 6) = B;
  d->hessian.block<3, 3>(3, 3) = A + B + B.transpose() + C;
  d->hessian.block<3, 3>(3, 6) = -B - C;
  d->hessian.block<3, 3>(6, 6) = C;
  d->hessian.block<3, 3>(3, 0) = d->hessian.block<3, 3>(0, 3).transpose();
  d->hessian.block<3, 3>(6, 0) = B.transpose();
  d->hessian.block<3, 3>(6, 3) = d->hessian.block<3, 3>(3, 6).transpose();
  return value;
}

double pointPoint(const Vector3d& x, const Vector3d& y, Derivatives<6>* d) {
  const Vector3d r = x - y;
  if (d) {
    d->gradient << 2.0 * r, -2.0 * r;
    d->hessian << 2.0 * I3, -2.0 * I3, -2.0 * I3, 2.0 * I3;
  }
  return r.squaredNorm();
}

// Squared distance between the lines through (p0, p1) and (q0, q1): (w . c)^2 / |c|^2 with
// w = q0 - p0, c = (p1 - p0) x (q1 - q0).
double lineLine(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0, const Vector3d& q1, Derivatives<12>* d) {
  const Vector3d w = q0 - p0, u = p1 - p0, v = q1 - q0;
  const Vector3d c = u.cross(v);
  const double gamma = w.dot(c), delta = c.dot(c);
  const double value = gamma * gamma / delta;
  if (!d) return value;
  const Vector3d gw = 2.0 * gamma * c / delta;
  const Vector3d lambda = 2.0 * gamma * w / delta - 2.0 * gamma * gamma * c / (delta * delta);
  Eigen::Matrix<double, 6, 6> Hwc;
  Hwc.block<3, 3>(0, 0) = 2.0 * c * c.transpose() / delta;
  Hwc.block<3, 3>(0, 3) = 2.0 * (c * w.transpose() + gamma * I3) / delta - 4.0 * gamma * c * c.transpose() / (delta * delta);
  Hwc.block<3, 3>(3, 0) = Hwc.block<3, 3>(0, 3).transpose();
  Hwc.block<3, 3>(3, 3) = 2.0 * w * w.transpose() / delta -
                          4.0 * gamma * (w * c.transpose() + c * w.transpose()) / (delta * delta) -
                          2.0 * gamma * gamma * I3 / (delta * delta) +
                          8.0 * gamma * gamma * c * c.transpose() / (delta * delta * delta);
  // (w, c) from y = (w, u, v): c = u x v = -[v]x u = [u]x v.
  Eigen::Matrix<double, 6, 9> K = Eigen::Matrix<double, 6, 9>::Zero();
  K.block<3, 3>(0, 0) = I3;
  K.block<3, 3>(3, 3) = -skew(v);
  K.block<3, 3>(3, 6) = skew(u);
  Eigen::Matrix<double, 9, 1> gy;
  gy << gw, v.cross(lambda), lambda.cross(u);
  Eigen::Matrix<double, 9, 9> Hy = K.transpose().lazyProduct(Hwc).lazyProduct(K);
  // lambda . (u x v) is bilinear in (u, v) with matrix -[lambda]x.
  Hy.block<3, 3>(3, 6) += -skew(lambda);
  Hy.block<3, 3>(6, 3) += skew(lambda);
  // y from (p0, p1, q0, q1): w = q0 - p0, u = p1 - p0, v = q1 - q0.
  static constexpr double C[3][4] = {{-1, 0, 1, 0}, {-1, 1, 0, 0}, {0, 0, -1, 1}};
  pullBack<3, 4>(gy, Hy, C, d);
  return value;
}

// Scatters derivatives of a function of some of the four points into the 12 variables.
template <int N>
void scatter(const Derivatives<N>& in, const int (&points)[N / 3], Derivatives<12>* out) {
  out->gradient.setZero();
  out->hessian.setZero();
  for (int i = 0; i < N / 3; ++i) {
    out->gradient.template segment<3>(3 * points[i]) += in.gradient.template segment<3>(3 * i);
    for (int j = 0; j < N / 3; ++j)
      out->hessian.template block<3, 3>(3 * points[i], 3 * points[j]) += in.hessian.template block<3, 3>(3 * i, 3 * j);
  }
}

}  // namespace

double pointSegmentDistanceSquared(const Vector3d& x, const Vector3d& a, const Vector3d& b, Derivatives<9>* d,
                                   DistanceCase* which) {
  const Vector3d e = b - a;
  const double t = (x - a).dot(e) / e.dot(e);
  if (t > 0 && t < 1) {
    if (which) *which = DistanceCase::PointEdge;
    return pointLine(x, a, b, d);
  }
  if (which) *which = DistanceCase::PointPoint;
  const bool atA = t <= 0;
  Derivatives<6> dp;
  const double value = pointPoint(x, atA ? a : b, d ? &dp : nullptr);
  if (d) {
    d->gradient.setZero();
    d->hessian.setZero();
    const int k = atA ? 1 : 2;
    d->gradient.segment<3>(0) = dp.gradient.segment<3>(0);
    d->gradient.segment<3>(3 * k) = dp.gradient.segment<3>(3);
    d->hessian.block<3, 3>(0, 0) = dp.hessian.block<3, 3>(0, 0);
    d->hessian.block<3, 3>(0, 3 * k) = dp.hessian.block<3, 3>(0, 3);
    d->hessian.block<3, 3>(3 * k, 0) = dp.hessian.block<3, 3>(3, 0);
    d->hessian.block<3, 3>(3 * k, 3 * k) = dp.hessian.block<3, 3>(3, 3);
  }
  return value;
}

double segmentDistanceSquared(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0, const Vector3d& q1,
                              Derivatives<12>* d, DistanceCase* which) {
  const Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r), c = d1.dot(r), b = d1.dot(d2);
  const double denom = a * e - b * b;  // |d1 x d2|^2
  const Vector3d* pts[4] = {&p0, &p1, &q0, &q1};

  if (denom <= 1e-10 * a * e) {
    // Nearly parallel: the nearest of the four endpoint-to-segment distances.
    static constexpr int kCombos[4][3] = {{0, 2, 3}, {1, 2, 3}, {2, 0, 1}, {3, 0, 1}};
    int best = 0;
    double bestValue = INFINITY;
    for (int i = 0; i < 4; ++i) {
      const double v = pointSegmentDistanceSquared(*pts[kCombos[i][0]], *pts[kCombos[i][1]], *pts[kCombos[i][2]], nullptr);
      if (v < bestValue) bestValue = v, best = i;
    }
    Derivatives<9> dl;
    const double value = pointSegmentDistanceSquared(*pts[kCombos[best][0]], *pts[kCombos[best][1]],
                                                     *pts[kCombos[best][2]], d ? &dl : nullptr, which);
    if (d) scatter<9>(dl, kCombos[best], d);
    return value;
  }

  // Closest parameters (Ericson, Real-Time Collision Detection, 5.1.9).
  double s = std::clamp((b * f - c * e) / denom, 0.0, 1.0);
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  const bool sInside = s > 0 && s < 1, tInside = t > 0 && t < 1;
  if (sInside && tInside) {
    if (which) *which = DistanceCase::EdgeEdge;
    return lineLine(p0, p1, q0, q1, d);
  }
  if (sInside || tInside) {
    // An endpoint of one edge against the interior of the other.
    const int idx[3] = {sInside ? (t <= 0 ? 2 : 3) : (s <= 0 ? 0 : 1), sInside ? 0 : 2, sInside ? 1 : 3};
    Derivatives<9> dl;
    const double value = pointSegmentDistanceSquared(*pts[idx[0]], *pts[idx[1]], *pts[idx[2]], d ? &dl : nullptr, which);
    if (d) scatter<9>(dl, idx, d);
    return value;
  }
  if (which) *which = DistanceCase::PointPoint;
  const int idx[2] = {s <= 0 ? 0 : 1, t <= 0 ? 2 : 3};
  Derivatives<6> dl;
  const double value = pointPoint(*pts[idx[0]], *pts[idx[1]], d ? &dl : nullptr);
  if (d) scatter<6>(dl, idx, d);
  return value;
}

}  // namespace cw::core::energy
