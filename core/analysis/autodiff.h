#pragma once
// Forward-mode automatic differentiation for the small element energies of the rod model: the
// value with its gradient (Dual1) or gradient and Hessian (Dual2) with respect to N local
// variables. Exact to rounding, so the rod Hessian is exact wherever it is evaluated. Internal to
// core/analysis.
#include <Eigen/Core>
#include <cmath>

namespace cw::core::ad {

/** Value and gradient with respect to N variables. */
template <int N>
struct Dual1 {
  using Vec = Eigen::Matrix<double, N, 1>;
  double v = 0.0;
  Vec g = Vec::Zero();
  Dual1() = default;
  Dual1(double value) : v(value) {}  // NOLINT: constants mix freely with variables
  static Dual1 variable(double value, int i) {
    Dual1 d(value);
    d.g[i] = 1.0;
    return d;
  }
  /** f(this) from f, f' and f'' at v (f'' unused at first order). */
  Dual1 chain(double f, double df, double) const {
    Dual1 r(f);
    r.g = df * g;
    return r;
  }
};

/** Value, gradient and Hessian with respect to N variables. */
template <int N>
struct Dual2 {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  double v = 0.0;
  Vec g = Vec::Zero();
  Mat h = Mat::Zero();
  Dual2() = default;
  Dual2(double value) : v(value) {}  // NOLINT
  static Dual2 variable(double value, int i) {
    Dual2 d(value);
    d.g[i] = 1.0;
    return d;
  }
  Dual2 chain(double f, double df, double ddf) const {
    Dual2 r(f);
    r.g = df * g;
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) r.h(i, j) = df * h(i, j) + ddf * g[i] * g[j];
    return r;
  }
};

// --- arithmetic, written once for both orders ------------------------------------------------
template <class D> struct IsDual : std::false_type {};
template <int N> struct IsDual<Dual1<N>> : std::true_type {};
template <int N> struct IsDual<Dual2<N>> : std::true_type {};
template <class D> using EnableDual = std::enable_if_t<IsDual<D>::value, int>;

template <int N> inline void addHessian(Dual1<N>&, const Dual1<N>&, double) {}
template <int N> inline void addHessian(Dual2<N>& r, const Dual2<N>& a, double s) { r.h += s * a.h; }

template <class D, EnableDual<D> = 0> D operator+(const D& a, const D& b) {
  D r = a;
  r.v += b.v;
  r.g += b.g;
  addHessian(r, b, 1.0);
  return r;
}
template <class D, EnableDual<D> = 0> D operator-(const D& a, const D& b) {
  D r = a;
  r.v -= b.v;
  r.g -= b.g;
  addHessian(r, b, -1.0);
  return r;
}
template <class D, EnableDual<D> = 0> D operator-(const D& a) { return a * -1.0; }
template <int N> Dual1<N> operator*(const Dual1<N>& a, const Dual1<N>& b) {
  Dual1<N> r(a.v * b.v);
  r.g = a.v * b.g + b.v * a.g;
  return r;
}
/** One pass over the Hessian: this product is most of the cost of an element. */
template <int N> Dual2<N> operator*(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> r(a.v * b.v);
  r.g = a.v * b.g + b.v * a.g;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) r.h(i, j) = a.v * b.h(i, j) + b.v * a.h(i, j) + a.g[i] * b.g[j] + b.g[i] * a.g[j];
  return r;
}
template <int N> Dual1<N> operator*(const Dual1<N>& a, double s) {
  Dual1<N> r(a.v * s);
  r.g = s * a.g;
  return r;
}
template <int N> Dual2<N> operator*(const Dual2<N>& a, double s) {
  Dual2<N> r(a.v * s);
  r.g = s * a.g;
  r.h = s * a.h;
  return r;
}
template <class D, EnableDual<D> = 0> D operator*(double s, const D& a) { return a * s; }
template <class D, EnableDual<D> = 0> D operator+(const D& a, double s) {
  D r = a;
  r.v += s;
  return r;
}
template <class D, EnableDual<D> = 0> D operator+(double s, const D& a) { return a + s; }
template <class D, EnableDual<D> = 0> D operator-(const D& a, double s) { return a + (-s); }
template <class D, EnableDual<D> = 0> D operator-(double s, const D& a) { return (-a) + s; }
template <class D, EnableDual<D> = 0> D inverse(const D& a) {
  const double i = 1.0 / a.v;
  return a.chain(i, -i * i, 2.0 * i * i * i);
}
template <class D, EnableDual<D> = 0> D operator/(const D& a, const D& b) { return a * inverse(b); }
template <class D, EnableDual<D> = 0> D operator/(const D& a, double s) { return a * (1.0 / s); }
template <class D, EnableDual<D> = 0> D operator/(double s, const D& a) { return s * inverse(a); }
template <class D, EnableDual<D> = 0> D& operator+=(D& a, const D& b) { return a = a + b; }

template <class D, EnableDual<D> = 0> D sqrt(const D& a) {
  const double f = std::sqrt(a.v);
  return a.chain(f, 0.5 / f, -0.25 / (f * a.v));
}
template <class D, EnableDual<D> = 0> D sin(const D& a) {
  const double s = std::sin(a.v);
  return a.chain(s, std::cos(a.v), -s);
}
template <class D, EnableDual<D> = 0> D cos(const D& a) {
  const double c = std::cos(a.v);
  return a.chain(c, -std::sin(a.v), -c);
}
/** x as a function of the variables first .. first + K - 1 of N: when x was computed in K
 *  variables standing for those (a frame that depends on a few of an element's inner
 *  variables), its derivatives are placed into their block. Cheaper than computing x in all N
 *  variables. */
template <int N, int K> Dual1<N> lift(const Dual1<K>& x, int first) {
  Dual1<N> r(x.v);
  r.g.template segment<K>(first) = x.g;
  return r;
}
template <int N, int K> Dual2<N> lift(const Dual2<K>& x, int first) {
  Dual2<N> r(x.v);
  r.g.template segment<K>(first) = x.g;
  r.h.template block<K, K>(first, first) = x.h;
  return r;
}

/** atan2(y, x) with phi_x = -y / s, phi_y = x / s, s = x^2 + y^2. */
template <int N> Dual1<N> atan2(const Dual1<N>& y, const Dual1<N>& x) {
  const double s = x.v * x.v + y.v * y.v;
  Dual1<N> r(std::atan2(y.v, x.v));
  r.g = (x.v / s) * y.g - (y.v / s) * x.g;
  return r;
}
template <int N> Dual2<N> atan2(const Dual2<N>& y, const Dual2<N>& x) {
  const double s = x.v * x.v + y.v * y.v, s2 = s * s;
  const double fx = -y.v / s, fy = x.v / s;
  const double fxx = 2.0 * x.v * y.v / s2, fyy = -fxx, fxy = (y.v * y.v - x.v * x.v) / s2;
  Dual2<N> r(std::atan2(y.v, x.v));
  r.g = fx * x.g + fy * y.g;
  r.h = fx * x.h + fy * y.h + fxx * x.g * x.g.transpose() + fyy * y.g * y.g.transpose() +
        fxy * (x.g * y.g.transpose() + y.g * x.g.transpose());
  return r;
}

inline double value(double a) { return a; }
template <class D, EnableDual<D> = 0> double value(const D& a) { return a.v; }

// --- 3-vectors over any scalar ---------------------------------------------------------------
template <class T>
struct Vec3 {
  T x, y, z;
  Vec3() : x(0.0), y(0.0), z(0.0) {}
  Vec3(T a, T b, T c) : x(a), y(b), z(c) {}
  explicit Vec3(const Eigen::Vector3d& v) : x(v.x()), y(v.y()), z(v.z()) {}
};
template <class A, class B> auto operator+(const Vec3<A>& a, const Vec3<B>& b) {
  using R = decltype(a.x + b.x);
  return Vec3<R>(a.x + b.x, a.y + b.y, a.z + b.z);
}
template <class A, class B> auto operator-(const Vec3<A>& a, const Vec3<B>& b) {
  using R = decltype(a.x - b.x);
  return Vec3<R>(a.x - b.x, a.y - b.y, a.z - b.z);
}
template <class S, class B> auto scale(const S& s, const Vec3<B>& b) {
  using R = decltype(s * b.x);
  return Vec3<R>(s * b.x, s * b.y, s * b.z);
}
template <class A, class B> auto dot(const Vec3<A>& a, const Vec3<B>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class A, class B> auto cross(const Vec3<A>& a, const Vec3<B>& b) {
  using R = decltype(a.y * b.z - a.z * b.y);
  return Vec3<R>(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
inline Vec3<double> vec(const Eigen::Vector3d& v) { return Vec3<double>(v); }

}  // namespace cw::core::ad
