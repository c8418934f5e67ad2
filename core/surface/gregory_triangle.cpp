#include "core/surface/gregory_triangle.h"

namespace cw::core::detail {
namespace {

/** A quartic Bernstein polynomial c u^i v^j w^k (w = 1 - u - v) and its derivatives in (u, v). */
struct Bernstein {
  double b, bu, bv, buu, buv, bvv;
};

Bernstein bernstein(int i, int j, const double pu[5], const double pv[5], const double pw[5]) {
  static const double factorial[5] = {1, 1, 2, 6, 24};
  const int k = 4 - i - j;
  const double c = 24.0 / (factorial[i] * factorial[j] * factorial[k]);
  // u^a v^b w^c, zero when an exponent is negative.
  const auto f = [&](int a, int b, int e) { return a < 0 || b < 0 || e < 0 ? 0.0 : pu[a] * pv[b] * pw[e]; };
  Bernstein r;
  r.b = c * f(i, j, k);
  r.bu = c * (i * f(i - 1, j, k) - k * f(i, j, k - 1));
  r.bv = c * (j * f(i, j - 1, k) - k * f(i, j, k - 1));
  r.buu = c * (i * (i - 1) * f(i - 2, j, k) - 2 * i * k * f(i - 1, j, k - 1) + k * (k - 1) * f(i, j, k - 2));
  r.buv = c * (i * j * f(i - 1, j - 1, k) - i * k * f(i - 1, j, k - 1) - j * k * f(i, j - 1, k - 1) +
               k * (k - 1) * f(i, j, k - 2));
  r.bvv = c * (j * (j - 1) * f(i, j - 2, k) - 2 * j * k * f(i, j - 1, k - 1) + k * (k - 1) * f(i, j, k - 2));
  return r;
}

/** A rational blend weight and its derivatives. */
struct Blend {
  double r = 1, ru = 0, rv = 0, ruu = 0, ruv = 0, rvv = 0;
  Blend complement() const { return {1 - r, -ru, -rv, -ruu, -ruv, -rvv}; }
};

}  // namespace

void gregoryTriangleBasis(double s, double t, double w[18], double ws[18], double wt[18], double wss[18],
                          double wst[18], double wtt[18]) {
  const double u = s, v = t, x = 1.0 - s - t;  // x is the third barycentric coordinate
  double pu[5] = {1}, pv[5] = {1}, px[5] = {1};
  for (int e = 1; e < 5; ++e) pu[e] = pu[e - 1] * u, pv[e] = pv[e - 1] * v, px[e] = px[e - 1] * x;

  const auto put = [&](int g, const Bernstein& b) {
    w[g] = b.b, ws[g] = b.bu, wt[g] = b.bv, wss[g] = b.buu, wst[g] = b.buv, wtt[g] = b.bvv;
  };
  const auto putBlended = [&](int g, const Bernstein& b, const Blend& r) {
    w[g] = b.b * r.r;
    ws[g] = b.bu * r.r + b.b * r.ru;
    wt[g] = b.bv * r.r + b.b * r.rv;
    wss[g] = b.buu * r.r + 2 * b.bu * r.ru + b.b * r.ruu;
    wst[g] = b.buv * r.r + b.bu * r.rv + b.bv * r.ru + b.b * r.ruv;
    wtt[g] = b.bvv * r.r + 2 * b.bv * r.rv + b.b * r.rvv;
  };
  const auto B = [&](int i, int j) { return bernstein(i, j, pu, pv, px); };

  // Boundary Bezier points (u-exponent i, v-exponent j) to Gregory points, corner by corner.
  put(0, B(0, 0)), put(1, B(1, 0)), put(2, B(0, 1));
  put(5, B(4, 0)), put(6, B(3, 1)), put(7, B(3, 0));
  put(10, B(0, 4)), put(11, B(0, 3)), put(12, B(1, 3));
  put(15, B(2, 0)), put(16, B(2, 2)), put(17, B(0, 2));

  // Each interior Bezier point blends two face points; the blends are singular only at the
  // corner they belong to, where their Bernstein factor vanishes to second order.
  Blend r0, r2, r4;
  if (const double d = u + v; d > 0)  // u / (u + v), near corner 0
    r0 = {u / d, v / (d * d), -u / (d * d), -2 * v / (d * d * d), (u - v) / (d * d * d), 2 * u / (d * d * d)};
  if (const double d = 1 - u; d > 0)  // v / (v + x), near corner 1
    r2 = {v / d, v / (d * d), 1 / d, 2 * v / (d * d * d), 1 / (d * d), 0};
  if (const double d = 1 - v; d > 0)  // x / (x + u), near corner 2
    r4 = {x / d, -1 / d, -u / (d * d), 0, -1 / (d * d), -2 * u / (d * d * d)};
  const Bernstein b112 = B(1, 1), b211 = B(2, 1), b121 = B(1, 2);
  putBlended(3, b112, r0), putBlended(4, b112, r0.complement());
  putBlended(8, b211, r2), putBlended(9, b211, r2.complement());
  putBlended(13, b121, r4), putBlended(14, b121, r4.complement());
}

}  // namespace cw::core::detail
