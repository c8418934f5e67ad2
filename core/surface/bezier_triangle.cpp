#include "core/surface/bezier_triangle.h"

#include <Eigen/LU>

#include <cmath>

namespace cw::core::detail {
namespace {

/** One de Casteljau step from degree n to n - 1: c_ij = s a_(i+1)j + t a_i(j+1) + w a_ij. */
template <int N>
void step(const Eigen::Vector3d (&a)[N + 1][N + 1], Eigen::Vector3d (&c)[N][N], double s, double t, double w) {
  for (int j = 0; j < N; ++j)
    for (int i = 0; i + j < N; ++i) c[i][j] = s * a[i + 1][j] + t * a[i][j + 1] + w * a[i][j];
}

}  // namespace

std::array<Eigen::Vector2d, kBezierPoints> bezierLattice() {
  std::array<Eigen::Vector2d, kBezierPoints> out;
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i + j <= 4; ++i) out[bezierIndex(i, j)] = Eigen::Vector2d(i / 4.0, j / 4.0);
  return out;
}

const Eigen::Matrix<double, kBezierPoints, kBezierPoints>& bernsteinLatticeInverse() {
  static const Eigen::Matrix<double, kBezierPoints, kBezierPoints> inverse = [] {
    static const double factorial[5] = {1, 1, 2, 6, 24};
    Eigen::Matrix<double, kBezierPoints, kBezierPoints> m;
    const auto lattice = bezierLattice();
    for (int p = 0; p < kBezierPoints; ++p) {
      const double s = lattice[p].x(), t = lattice[p].y(), w = 1 - s - t;
      for (int j = 0; j <= 4; ++j)
        for (int i = 0; i + j <= 4; ++i) {
          const int k = 4 - i - j;
          m(p, bezierIndex(i, j)) = 24.0 / (factorial[i] * factorial[j] * factorial[k]) * std::pow(s, i) *
                                    std::pow(t, j) * std::pow(w, k);
        }
    }
    return Eigen::Matrix<double, kBezierPoints, kBezierPoints>(m.fullPivLu().inverse());
  }();
  return inverse;
}

void evaluateQuarticBezier(const Eigen::Vector3d* b, double s, double t, BezierDerivatives& out) {
  const double w = 1.0 - s - t;
  Eigen::Vector3d l4[5][5], l3[4][4], l2[3][3], l1[2][2];
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i + j <= 4; ++i) l4[i][j] = b[bezierIndex(i, j)];
  step<4>(l4, l3, s, t, w);
  step<3>(l3, l2, s, t, w);
  step<2>(l2, l1, s, t, w);
  out.x = s * l1[1][0] + t * l1[0][1] + w * l1[0][0];
  out.xs = 4.0 * (l1[1][0] - l1[0][0]);
  out.xt = 4.0 * (l1[0][1] - l1[0][0]);
  out.xss = 12.0 * (l2[2][0] - 2.0 * l2[1][0] + l2[0][0]);
  out.xst = 12.0 * (l2[1][1] - l2[1][0] - l2[0][1] + l2[0][0]);
  out.xtt = 12.0 * (l2[0][2] - 2.0 * l2[0][1] + l2[0][0]);
}

Eigen::Vector3d quarticBezierPosition(const Eigen::Vector3d* b, double s, double t) {
  const double w = 1.0 - s - t;
  Eigen::Vector3d l4[5][5], l3[4][4], l2[3][3], l1[2][2];
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i + j <= 4; ++i) l4[i][j] = b[bezierIndex(i, j)];
  step<4>(l4, l3, s, t, w);
  step<3>(l3, l2, s, t, w);
  step<2>(l2, l1, s, t, w);
  return s * l1[1][0] + t * l1[0][1] + w * l1[0][0];
}

}  // namespace cw::core::detail
