#pragma once
// The Jacobian of a bend-twist element's strains, derived by hand (a reverse pass through
// rodkernel::bendTwistStrains), for the energy gradient and the Gauss-Newton tangent. Forward AD
// carried eight derivatives through every operation of the strains; the reverse pass costs
// about three evaluations of them. Internal to core/analysis.
#include "core/analysis/rod_kernels.h"

#include <Eigen/Core>
#include <cmath>

namespace cw::core::rodkernel {

/** A frame from its inner variables z (innerFrame), and the reverse pass that takes adjoints of
 *  its vectors t, m1, m2 (stacked, 9 entries) to adjoints of z. An edge's frame is
 *  differentiated by hand (forward AD of it in its four variables was a sixth of a probe's load
 *  cases); a body's, rarer, by forward AD in its three rotation variables. */
class FramePass {
public:
  using V = Eigen::Vector3d;

  FramePass(const FrameSlot& f, const Eigen::Vector3d& edge, const double* z) : body_(f.body) {
    value_ = innerFrame(f, edge, z);  // the value exactly as the energy's own evaluation has it
    if (body_) {
      using Small = ad::Dual1<3>;
      std::array<Small, 4> w;
      for (int k = 0; k < 3; ++k) w[k] = Small::variable(z[k], k);
      const Frame<Small> s = innerFrame(f, edge, w.data());
      const Vec3<Small>* rows[3] = {&s.t, &s.m1, &s.m2};
      for (int r = 0; r < 3; ++r) {
        bodyJacobian_.row(3 * r) = rows[r]->x.g.transpose();
        bodyJacobian_.row(3 * r + 1) = rows[r]->y.g.transpose();
        bodyJacobian_.row(3 * r + 2) = rows[r]->z.g.transpose();
      }
      return;
    }
    // The intermediate values of edgeFrame.
    const V e = edge + V(z[0], z[1], z[2]);
    length_ = e.norm();
    t_ = e / length_;
    tangent0_ = f.tangent;
    director0_ = f.director;
    beta_ = tangent0_.cross(t_);
    g_ = 1.0 / (1.0 + tangent0_.dot(t_));
    w_ = beta_.cross(director0_);
    zz_ = beta_.cross(w_);
    a1_ = director0_ + w_ + g_ * zz_;
    a2_ = t_.cross(a1_);
    cos_ = std::cos(z[3]);
    sin_ = std::sin(z[3]);
    m1_ = cos_ * a1_ + sin_ * a2_;
  }

  const Frame<double>& value() const { return value_; }

  /** Adjoints of z (innerCount entries used) from those of (t, m1, m2). */
  Eigen::Matrix<double, 1, 4> adjoint(const Eigen::Matrix<double, 9, 1>& bar) const {
    Eigen::Matrix<double, 1, 4> out = Eigen::Matrix<double, 1, 4>::Zero();
    if (body_) {
      out.leftCols<3>() = bar.transpose() * bodyJacobian_;
      return out;
    }
    // m2 = t x m1; m1 = cos a1 + sin a2; a2 = t x a1.
    V tBar = V(bar.segment<3>(0)) + m1_.cross(V(bar.segment<3>(6)));
    const V m1Bar = V(bar.segment<3>(3)) + V(bar.segment<3>(6)).cross(t_);
    out[3] = m1Bar.dot(-sin_ * a1_ + cos_ * a2_);
    V a1Bar = cos_ * m1Bar;
    const V a2Bar = sin_ * m1Bar;
    tBar += a1_.cross(a2Bar);
    a1Bar += a2Bar.cross(t_);
    // a1 = transport(tangent0, t, director0) = d0 + w + g zz, zz = beta x w, w = beta x d0.
    const double gBar = a1Bar.dot(zz_);
    const V zBar = g_ * a1Bar;
    V betaBar = w_.cross(zBar);
    const V wBar = a1Bar + zBar.cross(beta_);
    betaBar += director0_.cross(wBar);
    const double cBar = -g_ * g_ * gBar;  // g = 1 / (1 + c), c = tangent0 . t
    tBar += betaBar.cross(tangent0_) + cBar * tangent0_;
    // t = e / |e|.
    out.leftCols<3>() = ((tBar - tBar.dot(t_) * t_) / length_).transpose();
    return out;
  }

private:
  bool body_;
  Frame<double> value_;
  Eigen::Matrix<double, 9, 3> bodyJacobian_ = Eigen::Matrix<double, 9, 3>::Zero();
  V t_, tangent0_, director0_, beta_, w_, zz_, a1_, a2_, m1_;
  double length_ = 1, g_ = 1, cos_ = 1, sin_ = 0;
};

/** Strains (k1, k2, twist) of frames A -> B, exactly as bendTwistStrains computes them, with
 *  the intermediate values the reverse pass needs. */
class StrainPass {
public:
  using V = Eigen::Vector3d;

  StrainPass(const Frame<double>& A, const Frame<double>& B, double restTwist)
      : tA_(eig(A.t)), m1A_(eig(A.m1)), m2A_(eig(A.m2)), tB_(eig(B.t)), m1B_(eig(B.m1)), m2B_(eig(B.m2)),
        cosRest_(std::cos(restTwist)), sinRest_(std::sin(restTwist)) {
    bendTwistStrains(A, B, restTwist, strains_[0], strains_[1], strains_[2]);
    c_ = tA_.dot(tB_);
    beta_ = tA_.cross(tB_);
    f_ = 2.0 / (1.0 + c_);
    kb_ = f_ * beta_;
    w_ = beta_.cross(m1A_);
    z_ = beta_.cross(w_);
    u_ = m1A_ + w_ + (0.5 * f_) * z_;
    v_ = cosRest_ * u_ + sinRest_ * tB_.cross(u_);
    x_ = v_.dot(m1B_);
    y_ = v_.dot(m1B_.cross(tB_));
  }

  const V& strains() const { return strains_; }

  /** seed . d(strains)/d(frame vectors): the adjoints of A's and B's t, m1, m2 (t, m1, m2
   *  stacked, as FramePass::adjoint takes them). */
  void adjoint(const V& seed, Eigen::Matrix<double, 9, 1>& a, Eigen::Matrix<double, 9, 1>& b) const {
    V tA = V::Zero(), m1A = V::Zero(), m2A = V::Zero(), tB = V::Zero(), m1B = V::Zero(), m2B = V::Zero();
    // Bending: k1 = (m2A + m2B) . kb / 2, k2 = -(m1A + m1B) . kb / 2, kb = f beta.
    const V kbBar = 0.5 * seed[0] * (m2A_ + m2B_) - 0.5 * seed[1] * (m1A_ + m1B_);
    m2A += 0.5 * seed[0] * kb_, m2B += 0.5 * seed[0] * kb_;
    m1A -= 0.5 * seed[1] * kb_, m1B -= 0.5 * seed[1] * kb_;
    V betaBar = f_ * kbBar;
    const double fBar = kbBar.dot(beta_);
    // Twist: atan2(Y, X), X = v . m1B, Y = v . (m1B x tB).
    const double r2 = x_ * x_ + y_ * y_;
    const double xBar = -y_ / r2 * seed[2], yBar = x_ / r2 * seed[2];
    const V vBar = yBar * m1B_.cross(tB_) + xBar * m1B_;
    m1B += yBar * tB_.cross(v_) + xBar * v_;
    tB += yBar * v_.cross(m1B_);
    // v = cos(rest) u + sin(rest) tB x u.
    const V uBar = cosRest_ * vBar + (sinRest_ * vBar).cross(tB_);
    tB += u_.cross(sinRest_ * vBar);
    // u = m1A + w + g z, z = beta x w, w = beta x m1A, g = 1 / (1 + c) = f / 2.
    m1A += uBar;
    const double g = 0.5 * f_;
    const double gBar = uBar.dot(z_);
    const V zBar = g * uBar;
    betaBar += w_.cross(zBar);
    const V wBar = uBar + zBar.cross(beta_);
    betaBar += m1A_.cross(wBar);
    m1A += wBar.cross(beta_);
    // g = 1 / (1 + c), f = 2 / (1 + c); c = tA . tB, beta = tA x tB.
    const double cBar = -g * g * gBar - 0.5 * f_ * f_ * fBar;
    tA += tB_.cross(betaBar) + cBar * tB_;
    tB += betaBar.cross(tA_) + cBar * tA_;
    a << tA, m1A, m2A;
    b << tB, m1B, m2B;
  }

private:
  static V eig(const Vec3<double>& v) { return {v.x, v.y, v.z}; }
  V tA_, m1A_, m2A_, tB_, m1B_, m2B_;
  double cosRest_, sinRest_;
  V strains_;
  double c_ = 0, f_ = 0, x_ = 0, y_ = 0;
  V beta_, kb_, w_, z_, u_, v_;
};

/** d(node position)/d(its body's rotation variables) at the local values q: the Cayley
 *  rotation of the arm differentiated in its three variables. */
inline Eigen::Matrix3d armJacobian(const NodeSlot& s, const double* q) {
  using Small = ad::Dual1<3>;
  const Vec3<Small> w(Small::variable(q[s.rot], 0), Small::variable(q[s.rot + 1], 1), Small::variable(q[s.rot + 2], 2));
  const Vec3<Small> r = cayleyRotate(w, ad::vec(s.arm));
  Eigen::Matrix3d out;
  out << r.x.g.transpose(), r.y.g.transpose(), r.z.g.transpose();
  return out;
}

/** sum_k g_k d2(node position)_k / d(rotation variables)^2 at the local values q: the
 *  curvature of the arm's Cayley rotation, weighted by g. */
inline Eigen::Matrix3d armCurvature(const NodeSlot& s, const double* q, const Eigen::Vector3d& g) {
  using Small = ad::Dual2<3>;
  const Vec3<Small> w(Small::variable(q[s.rot], 0), Small::variable(q[s.rot + 1], 1), Small::variable(q[s.rot + 2], 2));
  const Vec3<Small> r = cayleyRotate(w, ad::vec(s.arm));
  return g.x() * r.x.h + g.y() * r.y.h + g.z() * r.z.h;
}

/** Rows of derivatives in the local variables of an element (at most LocalDofs::kMax). */
template <int R>
using LocalRows = Eigen::Matrix<double, R, LocalDofs::kMax>;

/** Adds d (R x 3, derivatives in a node's position) chained to the local variables. */
template <int R>
void chainNode(const NodeSlot& s, const double* q, const Eigen::Matrix<double, R, 3>& d, LocalRows<R>& out) {
  out.template middleCols<3>(s.pos) += d;
  if (s.rot >= 0) out.template middleCols<3>(s.rot) += d * armJacobian(s, q);
}

/** Adds dz (R x 4, derivatives in a frame's inner variables, see innerOf) chained to the local
 *  variables. */
template <int R>
void chainFrame(const FrameSlot& f, const double* q, const Eigen::Matrix<double, R, 4>& dz, LocalRows<R>& out) {
  if (f.body) {
    out.template middleCols<3>(f.var) += dz.template leftCols<3>();
    return;
  }
  const Eigen::Matrix<double, R, 3> de = dz.template leftCols<3>();
  chainNode<R>(f.b, q, de, out);
  chainNode<R>(f.a, q, -de, out);
  out.col(f.var) += dz.col(3);
}

/** A bend-twist element's strains at local values q, and the means to differentiate them: the
 *  frames' Jacobians in their inner variables and the strains' reverse pass. */
class ElementStrains {
public:
  ElementStrains(const FrameSlot& a, const Eigen::Vector3d& edgeA, const FrameSlot& b, const Eigen::Vector3d& edgeB,
                 double restTwist, const double* q)
      : a_(a), b_(b), q_(q), fa_(frameAt(a, edgeA, q)), fb_(frameAt(b, edgeB, q)),
        pass_(fa_.value(), fb_.value(), restTwist) {}

  const Eigen::Vector3d& value() const { return pass_.strains(); }

  /** seed^T d(strains)/dq for R seeds (rows of `seeds`), added to out. */
  template <int R>
  void chain(const Eigen::Matrix<double, R, 3>& seeds, LocalRows<R>& out) const {
    Eigen::Matrix<double, R, 4> za, zb;
    Eigen::Matrix<double, 9, 1> sa, sb;
    for (int r = 0; r < R; ++r) {
      pass_.adjoint(seeds.row(r).transpose(), sa, sb);
      za.row(r) = fa_.adjoint(sa);
      zb.row(r) = fb_.adjoint(sb);
    }
    chainFrame<R>(a_, q_, za, out);
    chainFrame<R>(b_, q_, zb, out);
  }

private:
  static FramePass frameAt(const FrameSlot& f, const Eigen::Vector3d& edge, const double* q) {
    double z[4] = {0, 0, 0, 0};
    innerOf(f, edge, q, z);
    return FramePass(f, edge, z);
  }
  const FrameSlot& a_;
  const FrameSlot& b_;
  const double* q_;
  FramePass fa_, fb_;
  StrainPass pass_;
};

}  // namespace cw::core::rodkernel
