#pragma once
// Element energies of the rod model, written once over any scalar (double, Dual1, Dual2). Each
// element sees a few local variables q: increments of node positions, body centres, body
// rotation vectors and edge twists from the current state. Internal to core/analysis.
#include "core/analysis/autodiff.h"

#include <Eigen/Core>
#include <array>
#include <type_traits>

namespace cw::core::rodkernel {

using ad::Vec3;

/** Rotation of y by the Cayley map of w, an exact rotation whose first and second derivatives
 *  at w = 0 equal those of exp([w]x): R y = y + (4 w x y + 2 w x (w x y)) / (4 + |w|^2). */
template <class T, class Y>
Vec3<T> cayleyRotate(const Vec3<T>& w, const Vec3<Y>& y) {
  const Vec3<T> wy = ad::cross(w, y);
  const T s = 1.0 / (4.0 + ad::dot(w, w));
  return y + ad::scale(s, ad::scale(4.0, wy) + ad::scale(2.0, ad::cross(w, wy)));
}

/** Parallel transport of v (perpendicular to unit t0) to unit t1: the rotation about t0 x t1
 *  taking t0 to t1, R = I + [b]x + [b]x^2 / (1 + c), b = t0 x t1, c = t0 . t1. */
template <class A, class B, class V>
auto transport(const Vec3<A>& t0, const Vec3<B>& t1, const Vec3<V>& v) {
  const auto b = ad::cross(t0, t1);
  const auto c = ad::dot(t0, t1);
  const auto bv = ad::cross(b, v);
  return v + bv + ad::scale(1.0 / (1.0 + c), ad::cross(b, bv));
}

/** A node position from the local variables: free, x = base + q[pos..]; attached to a body,
 *  x = centre + q[pos..] + R(q[rot..]) arm, with arm the current rotated rest offset. */
struct NodeSlot {
  int pos = -1;
  int rot = -1;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Vector3d arm = Eigen::Vector3d::Zero();
};

template <class T>
Vec3<T> nodePosition(const NodeSlot& s, const T* q) {
  const Vec3<T> d(q[s.pos], q[s.pos + 1], q[s.pos + 2]);
  const Vec3<double> base = ad::vec(s.base);
  if (s.rot < 0) return base + d;
  const Vec3<T> w(q[s.rot], q[s.rot + 1], q[s.rot + 2]);
  return base + d + cayleyRotate(w, ad::vec(s.arm));
}

/** A material frame: of a rod edge (its nodes, twist variable and current reference tangent and
 *  director) or of a body (its rotation variable and the current rotated rest frame). */
struct FrameSlot {
  bool body = false;
  int var = -1;  // theta for an edge, first rotation variable for a body
  NodeSlot a, b;
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();
  Eigen::Vector3d director = Eigen::Vector3d::UnitY();
};

template <class T>
struct Frame {
  Vec3<T> t, m1, m2;
};

/** The frame of a rod edge with edge vector e and twist theta: the reference frame follows the
 *  edge from its current tangent and director by time-parallel transport, then turns by theta. */
template <class T>
Frame<T> edgeFrame(const Eigen::Vector3d& tangent, const Eigen::Vector3d& director, const Vec3<T>& e, const T& theta) {
  Frame<T> out;
  using std::sqrt;
  out.t = ad::scale(1.0 / sqrt(ad::dot(e, e)), e);
  const Vec3<T> a1 = transport(ad::vec(tangent), out.t, ad::vec(director));
  const Vec3<T> a2 = ad::cross(out.t, a1);
  using std::cos;
  using std::sin;
  out.m1 = ad::scale(cos(theta), a1) + ad::scale(sin(theta), a2);
  out.m2 = ad::cross(out.t, out.m1);
  return out;
}

/** The frame a body carries, turned by the Cayley rotation of w. */
template <class T>
Frame<T> bodyFrame(const Eigen::Vector3d& tangent, const Eigen::Vector3d& director, const Vec3<T>& w) {
  Frame<T> out;
  out.t = cayleyRotate(w, ad::vec(tangent));
  out.m1 = cayleyRotate(w, ad::vec(director));
  out.m2 = ad::cross(out.t, out.m1);
  return out;
}

template <class T>
Frame<T> materialFrame(const FrameSlot& f, const T* q) {
  if (f.body) return bodyFrame(f.tangent, f.director, Vec3<T>(q[f.var], q[f.var + 1], q[f.var + 2]));
  return edgeFrame(f.tangent, f.director, nodePosition(f.b, q) - nodePosition(f.a, q), q[f.var]);
}

/** Inner variables of a frame: an edge's frame depends on q only through its edge vector and
 *  twist (4 numbers), a body's through its rotation (3). Elements are differentiated in these
 *  and the result is chained to q, which is much cheaper than differentiating in q directly. */
inline int innerCount(const FrameSlot& f) { return f.body ? 3 : 4; }

/** The inner variables of f as functions of q, written to z: the edge vector's change from
 *  `edge` (the current one) and the twist, or the rotation. */
template <class T>
void innerOf(const FrameSlot& f, const Eigen::Vector3d& edge, const T* q, T* z) {
  if (f.body) {
    for (int k = 0; k < 3; ++k) z[k] = q[f.var + k];
    return;
  }
  const Vec3<T> e = nodePosition(f.b, q) - nodePosition(f.a, q) - ad::vec(edge);
  z[0] = e.x;
  z[1] = e.y;
  z[2] = e.z;
  z[3] = q[f.var];
}

/** The frame from inner variables (see innerOf). */
template <class T>
Frame<T> innerFrame(const FrameSlot& f, const Eigen::Vector3d& edge, const T* z) {
  if (f.body) return bodyFrame(f.tangent, f.director, Vec3<T>(z[0], z[1], z[2]));
  return edgeFrame(f.tangent, f.director, ad::vec(edge) + Vec3<T>(z[0], z[1], z[2]), z[3]);
}

template <class T> struct DualTraits;
template <int N> struct DualTraits<ad::Dual1<N>> {
  template <int K> using Sized = ad::Dual1<K>;
  static constexpr int size = N;
};
template <int N> struct DualTraits<ad::Dual2<N>> {
  template <int K> using Sized = ad::Dual2<K>;
  static constexpr int size = N;
};

/** innerFrame of the slot whose inner variables are z[first ..], where z[k] is variable k of
 *  its dual type (as the chained element evaluation sets them up): the frame is computed in its
 *  own 4 (or 3) variables and lifted, instead of carrying all of the element's through every
 *  operation. Measured on pack-sphere 83, three alternating runs of bench_analysis
 *  BM_Rod*_PackSphere83: the exact Hessian 0.51 to 0.80 times as long, a gradient 0.69 to 0.98. */
template <class T>
Frame<T> innerFrameAt(const FrameSlot& f, const Eigen::Vector3d& edge, const T* z, int first) {
  if constexpr (std::is_same_v<T, double>) {
    return innerFrame(f, edge, z + first);
  } else {
    using Small = typename DualTraits<T>::template Sized<4>;
    std::array<Small, 4> w;
    for (int k = 0; k < innerCount(f); ++k) w[k] = Small::variable(z[first + k].v, k);
    const Frame<Small> s = innerFrame(f, edge, w.data());
    constexpr int N = DualTraits<T>::size;
    const auto up = [first](const Vec3<Small>& v) {
      return Vec3<T>(ad::lift<N>(v.x, first), ad::lift<N>(v.y, first), ad::lift<N>(v.z, first));
    };
    return {up(s.t), up(s.m1), up(s.m2)};
  }
}

/** Material curvatures (kappa1, kappa2) and twist of consecutive frames A -> B. kb is the
 *  curvature binormal 2 tA x tB / (1 + tA . tB); the twist is the angle from A's director,
 *  parallel transported to B and turned by the rest twist, to B's director, so it is a small
 *  angle near rest whatever the rest twist. */
template <class T>
void bendTwistStrains(const Frame<T>& A, const Frame<T>& B, double restTwist, T& k1, T& k2, T& twist) {
  const Vec3<T> kb = ad::scale(2.0 / (1.0 + ad::dot(A.t, B.t)), ad::cross(A.t, B.t));
  k1 = 0.5 * ad::dot(A.m2 + B.m2, kb);
  k2 = -0.5 * ad::dot(A.m1 + B.m1, kb);
  const Vec3<T> u = transport(A.t, B.t, A.m1);
  const Vec3<T> v = ad::scale(std::cos(restTwist), u) + ad::scale(std::sin(restTwist), ad::cross(B.t, u));
  using std::atan2;
  twist = atan2(ad::dot(ad::cross(v, B.m1), B.t), ad::dot(v, B.m1));
}

template <class T>
T bendTwistEnergy(const Frame<T>& a, const Frame<T>& b, double length, const Eigen::Vector2d& restCurvature,
                  double restTwist, double ei, double gj) {
  T k1, k2, tw;
  bendTwistStrains(a, b, restTwist, k1, k2, tw);
  const T d1 = k1 - restCurvature[0], d2 = k2 - restCurvature[1];
  return (0.5 * ei / length) * (d1 * d1 + d2 * d2) + (0.5 * gj / length) * (tw * tw);
}

template <class T>
T bendTwistEnergy(const FrameSlot& a, const FrameSlot& b, double length, const Eigen::Vector2d& restCurvature,
                  double restTwist, double ei, double gj, const T* q) {
  return bendTwistEnergy(materialFrame(a, q), materialFrame(b, q), length, restCurvature, restTwist, ei, gj);
}

/** Axial strain energy of an edge vector e, EA / 2 (|e| / l - 1)^2 l. */
template <class T>
T stretchFromEdge(const Vec3<T>& e, double restLength, double ea) {
  using std::sqrt;
  const T strain = sqrt(ad::dot(e, e)) * (1.0 / restLength) - 1.0;
  return (0.5 * ea * restLength) * (strain * strain);
}

template <class T>
T stretchEnergy(const NodeSlot& a, const NodeSlot& b, double restLength, double ea, const T* q) {
  return stretchFromEdge(nodePosition(b, q) - nodePosition(a, q), restLength, ea);
}

/** Local variables of one element: blocks of global DOFs, each taken once. */
struct LocalDofs {
  static constexpr int kMax = 20;
  std::array<int, kMax> global{};
  int count = 0;
  /** Local offset of the block of n DOFs starting at global DOF g (added if new). */
  int add(int g, int n) {
    for (int i = 0; i < count; ++i)
      if (global[i] == g) return i;
    const int at = count;
    for (int i = 0; i < n; ++i) global[count++] = g + i;
    return at;
  }
};

}  // namespace cw::core::rodkernel
