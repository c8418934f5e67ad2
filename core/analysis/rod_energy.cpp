#include "core/analysis/rod_energy.h"

#include "core/analysis/rod_kernels.h"
#include "core/analysis/rod_strain_jacobian.h"
#include "core/util/input_error.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace cw::core {
namespace {

using rodkernel::FrameSlot;
using rodkernel::LocalDofs;
using rodkernel::NodeSlot;

Eigen::Vector3d toEigen(const ad::Vec3<double>& v) { return {v.x, v.y, v.z}; }

Eigen::Matrix3d cayley(const Eigen::Vector3d& w) {
  Eigen::Matrix3d r;
  const ad::Vec3<double> wv = ad::vec(w);
  for (int c = 0; c < 3; ++c) r.col(c) = toEigen(rodkernel::cayleyRotate(wv, ad::vec(Eigen::Vector3d::Unit(c))));
  return r;
}

NodeSlot nodeSlot(const RodModel& m, const RodState& s, int node, LocalDofs& local) {
  const RodNode& n = m.nodes()[node];
  NodeSlot slot;
  if (n.body < 0) {
    slot.pos = local.add(n.dof, 3);
    slot.base = s.positions[node];
  } else {
    const int at = local.add(m.bodies()[n.body].dof, 6);
    slot.pos = at;
    slot.rot = at + 3;
    slot.base = s.centers[n.body];
    slot.arm = s.rotations[n.body] * n.offset;
  }
  return slot;
}

FrameSlot frameSlot(const RodModel& m, const RodState& s, const FrameSide& side, LocalDofs& local) {
  FrameSlot f;
  const RodEdge& e = m.edges()[side.edge];
  if (side.body >= 0) {
    f.body = true;
    f.var = local.add(m.bodies()[side.body].dof, 6) + 3;
    f.tangent = s.rotations[side.body] * e.restTangent;
    f.director = s.rotations[side.body] * e.restFrame;
  } else {
    f.a = nodeSlot(m, s, e.a, local);
    f.b = nodeSlot(m, s, e.b, local);
    f.var = local.add(e.dof, 1);
    f.tangent = s.tangents[side.edge];
    f.director = s.directors[side.edge];
  }
  return f;
}

struct Accumulator {
  double energy = 0.0;
  Eigen::VectorXd* gradient = nullptr;
  std::vector<Eigen::Triplet<double>>* triplets = nullptr;
  bool gaussNewton = false;  // bending and twisting: only J^T C J into the triplets
};

double localValue(const Eigen::VectorXd& delta, const LocalDofs& l, int i) {
  return delta.size() == 0 || i >= l.count ? 0.0 : delta[l.global[i]];
}

template <class D, int N, class Kernel>
void evalDual(const Kernel& kernel, const LocalDofs& l, const Eigen::VectorXd& delta, Accumulator& acc) {
  std::array<D, N> q;
  for (int i = 0; i < N; ++i) q[i] = D::variable(localValue(delta, l, i), i);
  const D e = kernel(q.data());
  acc.energy += e.v;
  for (int i = 0; i < l.count; ++i) (*acc.gradient)[l.global[i]] += e.g[i];
  if constexpr (std::is_same_v<D, ad::Dual2<N>>)
    for (int j = 0; j < l.count; ++j)
      for (int i = 0; i < l.count; ++i)
        acc.triplets->emplace_back(l.global[i], l.global[j], e.h(i, j));  // structural zeros too
}

/** Runs an element kernel at the order requested: value only, with gradient, or with Hessian.
 *  Local variable counts are padded to a few sizes to bound the number of instantiations. */
template <class Kernel>
void evaluate(const Kernel& kernel, const LocalDofs& l, const Eigen::VectorXd& delta, Accumulator& acc) {
  if (!acc.gradient) {
    std::array<double, LocalDofs::kMax> q{};
    for (int i = 0; i < l.count; ++i) q[i] = localValue(delta, l, i);
    acc.energy += kernel(q.data());
    return;
  }
  const bool second = acc.triplets != nullptr;
#define CW_ROD_EVAL(N)                                                   \
  if (l.count <= N) {                                                    \
    if (second) evalDual<ad::Dual2<N>, N>(kernel, l, delta, acc);        \
    else evalDual<ad::Dual1<N>, N>(kernel, l, delta, acc);               \
    return;                                                              \
  }
  CW_ROD_EVAL(8)
  CW_ROD_EVAL(12)
  CW_ROD_EVAL(16)
  CW_ROD_EVAL(20)
#undef CW_ROD_EVAL
  throw std::logic_error("rod element with more than 20 local variables");
}

/** f(z(q)) by the chain rule: the few inner variables z (edge vectors, twists, rotations) are
 *  differentiated in the N local variables, f only in the M <= 8 inner ones, then
 *  g = J^T f_z and H = J^T f_zz J + sum_k f_z,k z_k,qq (the last term from body arms only). */
template <class DN, class DM, int N, int M, class ZFn, class Inner>
void evalChained(const ZFn& zOf, int m, const Inner& inner, const LocalDofs& l, const Eigen::VectorXd& delta,
                 Accumulator& acc) {
  std::array<DN, N> q;
  for (int i = 0; i < N; ++i) q[i] = DN::variable(localValue(delta, l, i), i);
  std::array<DN, M> z;
  zOf(q.data(), z.data());
  std::array<DM, M> w;
  for (int k = 0; k < M; ++k) w[k] = DM::variable(k < m ? z[k].v : 0.0, k);
  const DM e = inner(w.data());
  acc.energy += e.v;
  Eigen::Matrix<double, M, N> jac = Eigen::Matrix<double, M, N>::Zero();
  for (int k = 0; k < m; ++k) jac.row(k) = z[k].g.transpose();
  const Eigen::Matrix<double, N, 1> g = jac.transpose() * e.g;
  for (int i = 0; i < l.count; ++i) (*acc.gradient)[l.global[i]] += g[i];
  if constexpr (std::is_same_v<DM, ad::Dual2<M>>) {
    Eigen::Matrix<double, N, N> h = jac.transpose() * e.h * jac;
    for (int k = 0; k < m; ++k) h += e.g[k] * z[k].h;
    for (int j = 0; j < l.count; ++j)
      for (int i = 0; i < l.count; ++i) acc.triplets->emplace_back(l.global[i], l.global[j], h(i, j));  // structural zeros too
  }
}

template <int M, class ZFn, class Inner>
void evaluateChained(const ZFn& zOf, int m, const Inner& inner, const LocalDofs& l, const Eigen::VectorXd& delta,
                     Accumulator& acc) {
  if (!acc.gradient) {
    std::array<double, LocalDofs::kMax> q{};
    for (int i = 0; i < l.count; ++i) q[i] = localValue(delta, l, i);
    std::array<double, M> z{};
    zOf(q.data(), z.data());
    acc.energy += inner(z.data());
    return;
  }
  const bool second = acc.triplets != nullptr;
#define CW_ROD_CHAIN(N)                                                                          \
  if (l.count <= N) {                                                                            \
    if (second) evalChained<ad::Dual2<N>, ad::Dual2<M>, N, M>(zOf, m, inner, l, delta, acc);     \
    else evalChained<ad::Dual1<N>, ad::Dual1<M>, N, M>(zOf, m, inner, l, delta, acc);            \
    return;                                                                                      \
  }
  CW_ROD_CHAIN(8)
  CW_ROD_CHAIN(12)
  CW_ROD_CHAIN(16)
  CW_ROD_CHAIN(20)
#undef CW_ROD_CHAIN
  throw std::logic_error("rod element with more than 20 local variables");
}

/** A bend-twist element to first order (energy and gradient), or its Gauss-Newton tangent
 *  J^T C J (see rodGaussNewtonHessian), from the hand-derived Jacobian of its three strains
 *  (rodkernel::ElementStrains): one reverse pass for the gradient, three for J. */
void bendTwistFirstOrder(const BendTwistElement& el, const FrameSlot& a, const Eigen::Vector3d& edgeA,
                         const FrameSlot& b, const Eigen::Vector3d& edgeB, const Eigen::Vector3d& stiffness,
                         const LocalDofs& l, const Eigen::VectorXd& delta, Accumulator& acc) {
  std::array<double, LocalDofs::kMax> q{};
  for (int i = 0; i < l.count; ++i) q[i] = localValue(delta, l, i);
  const rodkernel::ElementStrains strains(a, edgeA, b, edgeB, el.restTwist, q.data());
  if (acc.gaussNewton) {
    rodkernel::LocalRows<3> j = rodkernel::LocalRows<3>::Zero();
    strains.chain<3>(Eigen::Matrix3d::Identity(), j);
    const rodkernel::LocalRows<3> cj = stiffness.asDiagonal() * j;
    for (int c = 0; c < l.count; ++c)
      for (int i = 0; i < l.count; ++i) acc.triplets->emplace_back(l.global[i], l.global[c], j.col(i).dot(cj.col(c)));
    return;
  }
  const Eigen::Vector3d& s = strains.value();
  const double d1 = s[0] - el.restCurvature[0], d2 = s[1] - el.restCurvature[1], tw = s[2];
  acc.energy += 0.5 * stiffness[0] * (d1 * d1 + d2 * d2) + 0.5 * stiffness[2] * (tw * tw);
  rodkernel::LocalRows<1> g = rodkernel::LocalRows<1>::Zero();
  strains.chain<1>(Eigen::RowVector3d(stiffness[0] * d1, stiffness[1] * d2, stiffness[2] * tw), g);
  for (int i = 0; i < l.count; ++i) (*acc.gradient)[l.global[i]] += g[i];
}

/** A stretching element's energy, gradient and (with triplets) exact Hessian, by hand:
 *  E(e) = EA l / 2 (|e| / l - 1)^2 of the edge vector e = x_b - x_a, whose Hessian in e is
 *  E_rr u u^T + E_r / r (I - u u^T), chained to the local variables (with the body arms'
 *  curvature where a node rides on a junction). Forward AD of it in 8 to 12 local variables was
 *  half of a Gauss-Newton tangent. */
void stretchDerivatives(const NodeSlot& a, const NodeSlot& b, const Eigen::Vector3d& current, double rest, double ea,
                        const LocalDofs& l, const Eigen::VectorXd& delta, Accumulator& acc) {
  std::array<double, LocalDofs::kMax> q{};
  for (int i = 0; i < l.count; ++i) q[i] = localValue(delta, l, i);
  const ad::Vec3<double> z = rodkernel::nodePosition(b, q.data()) - rodkernel::nodePosition(a, q.data()) - ad::vec(current);
  const Eigen::Vector3d e = current + Eigen::Vector3d(z.x, z.y, z.z);
  acc.energy += rodkernel::stretchFromEdge(ad::vec(e), rest, ea);
  const double r = e.norm(), er = ea * (r / rest - 1.0), err = ea / rest;
  const Eigen::Vector3d u = e / r, ge = er * u;
  rodkernel::LocalRows<3> de = rodkernel::LocalRows<3>::Zero();  // d e / d q
  rodkernel::chainNode<3>(b, q.data(), Eigen::Matrix3d::Identity(), de);
  rodkernel::chainNode<3>(a, q.data(), -Eigen::Matrix3d::Identity(), de);
  const rodkernel::LocalRows<1> g = ge.transpose() * de;
  for (int i = 0; i < l.count; ++i) (*acc.gradient)[l.global[i]] += g[i];
  if (!acc.triplets) return;
  const Eigen::Matrix3d he = err * u * u.transpose() + (er / r) * (Eigen::Matrix3d::Identity() - u * u.transpose());
  const rodkernel::LocalRows<3> hde = he * de;
  Eigen::Matrix<double, LocalDofs::kMax, LocalDofs::kMax> h;
  h.topLeftCorner(l.count, l.count).noalias() = de.leftCols(l.count).transpose().lazyProduct(hde.leftCols(l.count));
  for (const auto& [slot, sign] : {std::pair{&b, 1.0}, std::pair{&a, -1.0}})
    if (slot->rot >= 0) h.block<3, 3>(slot->rot, slot->rot) += rodkernel::armCurvature(*slot, q.data(), sign * ge);
  for (int c = 0; c < l.count; ++c)
    for (int i = 0; i < l.count; ++i) acc.triplets->emplace_back(l.global[i], l.global[c], h(i, c));
}

Eigen::Vector3d edgeVector(const RodModel& m, const RodState& s, int edge) {
  const RodEdge& e = m.edges()[edge];
  return s.positions[e.b] - s.positions[e.a];
}

void accumulateElastic(const RodModel& m, const RodState& s, const Eigen::VectorXd& delta, RodTerms terms,
                       Accumulator& acc) {
  if (terms == RodTerms::None) return;
  const double ea = m.stretchStiffness(), ei = m.bendingStiffness(), gj = m.twistStiffness();
  for (int i = 0; i < static_cast<int>(m.edges().size()); ++i) {
    const RodEdge& e = m.edges()[i];
    LocalDofs l;
    const NodeSlot a = nodeSlot(m, s, e.a, l), b = nodeSlot(m, s, e.b, l);
    const double rest = e.restLength;
    const Eigen::Vector3d current = edgeVector(m, s, i);
    if (acc.gradient) {
      stretchDerivatives(a, b, current, rest, ea, l, delta, acc);
      continue;
    }
    evaluateChained<4>(
        [&](const auto* q, auto* z) {
          const auto d = rodkernel::nodePosition(b, q) - rodkernel::nodePosition(a, q) - ad::vec(current);
          z[0] = d.x;
          z[1] = d.y;
          z[2] = d.z;
        },
        3,
        [&](const auto* z) {
          using T = std::remove_cv_t<std::remove_reference_t<decltype(z[0])>>;
          return rodkernel::stretchFromEdge(ad::vec(current) + ad::Vec3<T>(z[0], z[1], z[2]), rest, ea);
        },
        l, delta, acc);
  }
  for (const BendTwistElement& el : m.bendTwistElements()) {
    LocalDofs l;
    const FrameSlot a = frameSlot(m, s, el.a, l), b = frameSlot(m, s, el.b, l);
    const Eigen::Vector3d edgeA = a.body ? Eigen::Vector3d::Zero() : edgeVector(m, s, el.a.edge);
    const Eigen::Vector3d edgeB = b.body ? Eigen::Vector3d::Zero() : edgeVector(m, s, el.b.edge);
    const int ma = rodkernel::innerCount(a), mb = rodkernel::innerCount(b);
    const auto inner = [&](const auto* q, auto* z) {
      rodkernel::innerOf(a, edgeA, q, z);
      rodkernel::innerOf(b, edgeB, q, z + ma);
    };
    // The gradient and the Gauss-Newton tangent from the strains' Jacobian; values alone and the
    // exact Hessian (second derivatives of the strains) by the element's energy.
    if (acc.gradient && (!acc.triplets || acc.gaussNewton)) {
      bendTwistFirstOrder(el, a, edgeA, b, edgeB, Eigen::Vector3d(ei, ei, gj) / el.length, l, delta, acc);
      continue;
    }
    evaluateChained<8>(
        inner,
        ma + mb,
        [&](const auto* z) {
          return rodkernel::bendTwistEnergy(rodkernel::innerFrameAt(a, edgeA, z, 0),
                                            rodkernel::innerFrameAt(b, edgeB, z, ma), el.length, el.restCurvature,
                                            el.restTwist, ei, gj);
        },
        l, delta, acc);
  }
}

void accumulateLoads(const RodModel& m, const RodState& s, const Eigen::VectorXd& delta,
                     std::span<const NodalLoad> loads, Accumulator& acc) {
  for (const NodalLoad& load : loads) {
    if (load.node < 0 || load.node >= static_cast<int>(m.nodes().size())) {
      std::ostringstream msg;
      msg << "load at node " << load.node << ", but the model has " << m.nodes().size() << " nodes";
      throw InputError(msg.str());
    }
    const RodNode& n = m.nodes()[load.node];
    if (!load.force.allFinite() || !load.moment.allFinite()) throw InputError("a load is not finite");
    if (n.body < 0) {
      if (load.moment.squaredNorm() > 0) {
        std::ostringstream msg;
        msg << "a moment needs a node attached to a junction; node " << load.node << " is free";
        throw InputError(msg.str());
      }
      // Linear: -f . dx.
      const Eigen::Vector3d d = delta.size() ? Eigen::Vector3d(delta.segment<3>(n.dof)) : Eigen::Vector3d::Zero();
      acc.energy -= load.force.dot(d);
      if (acc.gradient) acc.gradient->segment<3>(n.dof) -= load.force;
      continue;
    }
    LocalDofs l;
    const NodeSlot slot = nodeSlot(m, s, load.node, l);
    const Eigen::Vector3d f = load.force, moment = load.moment;
    const Eigen::Vector3d x0 = s.positions[load.node];
    evaluate([&](const auto* q) {
      const auto x = rodkernel::nodePosition(slot, q) - ad::vec(x0);
      return -(ad::dot(ad::vec(f), x) + (q[slot.rot] * moment.x() + q[slot.rot + 1] * moment.y() +
                                         q[slot.rot + 2] * moment.z()));
    }, l, delta, acc);
  }
}

double run(const RodModel& m, const RodState& s, const Eigen::VectorXd& delta, std::span<const NodalLoad> loads,
           Eigen::VectorXd* gradient, Eigen::SparseMatrix<double>* hessian, RodTerms terms,
           bool gaussNewton = false) {
  if (delta.size() != 0 && delta.size() != m.dofCount()) {
    std::ostringstream msg;
    msg << "increment has " << delta.size() << " entries, the model " << m.dofCount() << " DOFs";
    throw InputError(msg.str());
  }
  Eigen::VectorXd localGradient;
  if (hessian && !gradient) gradient = &localGradient;
  std::vector<Eigen::Triplet<double>> triplets;
  Accumulator acc;
  if (gradient) {
    gradient->setZero(m.dofCount());
    acc.gradient = gradient;
  }
  if (hessian) {
    triplets.reserve(150 * (m.edges().size() + m.bendTwistElements().size()));
    acc.triplets = &triplets;
    acc.gaussNewton = gaussNewton;
  }
  accumulateElastic(m, s, delta, terms, acc);
  accumulateLoads(m, s, delta, loads, acc);
  if (hessian) {
    hessian->resize(m.dofCount(), m.dofCount());
    hessian->setFromTriplets(triplets.begin(), triplets.end());
  }
  return acc.energy;
}

}  // namespace

RodState restState(const RodModel& model) {
  RodState s;
  for (const RodNode& n : model.nodes()) s.positions.push_back(n.rest);
  for (const RodEdge& e : model.edges()) {
    s.tangents.push_back(e.restTangent);
    s.directors.push_back(e.restFrame);
  }
  for (const RodBody& b : model.bodies()) {
    s.centers.push_back(b.restCenter);
    s.rotations.push_back(Eigen::Matrix3d::Identity());
  }
  return s;
}

RodState applyIncrement(const RodModel& model, const RodState& state, const Eigen::VectorXd& delta) {
  if (delta.size() != model.dofCount()) throw InputError("increment does not match the model's DOF count");
  RodState s = state;
  for (std::size_t b = 0; b < model.bodies().size(); ++b) {
    const int dof = model.bodies()[b].dof;
    s.centers[b] += delta.segment<3>(dof);
    // Cayley rotations are exact; renormalising keeps products of many of them orthogonal.
    const Eigen::Quaterniond q(cayley(delta.segment<3>(dof + 3)) * state.rotations[b]);
    s.rotations[b] = q.normalized().toRotationMatrix();
  }
  for (std::size_t i = 0; i < model.nodes().size(); ++i) {
    const RodNode& n = model.nodes()[i];
    if (n.body < 0) s.positions[i] += delta.segment<3>(n.dof);
    else s.positions[i] = s.centers[n.body] + s.rotations[n.body] * n.offset;
  }
  for (std::size_t i = 0; i < model.edges().size(); ++i) {
    const RodEdge& e = model.edges()[i];
    const Eigen::Vector3d t = (s.positions[e.b] - s.positions[e.a]).normalized();
    const Eigen::Vector3d a1 =
        toEigen(rodkernel::transport(ad::vec(state.tangents[i]), ad::vec(t), ad::vec(state.directors[i])));
    const double theta = delta[e.dof];
    Eigen::Vector3d d = std::cos(theta) * a1 + std::sin(theta) * t.cross(a1);
    d = (d - d.dot(t) * t).normalized();  // keep the director exactly perpendicular
    s.tangents[i] = t;
    s.directors[i] = d;
  }
  return s;
}

double rodEnergy(const RodModel& model, const RodState& state, const Eigen::VectorXd& delta,
                 Eigen::VectorXd* gradient, Eigen::SparseMatrix<double>* hessian, RodTerms terms) {
  return run(model, state, delta, {}, gradient, hessian, terms);
}

double rodPotential(const RodModel& model, const RodState& state, const Eigen::VectorXd& delta,
                    std::span<const NodalLoad> loads, Eigen::VectorXd* gradient,
                    Eigen::SparseMatrix<double>* hessian, RodTerms terms) {
  return run(model, state, delta, loads, gradient, hessian, terms);
}

void rodGaussNewtonHessian(const RodModel& model, const RodState& state, std::span<const NodalLoad> loads,
                           Eigen::SparseMatrix<double>& hessian) {
  run(model, state, {}, loads, nullptr, &hessian, RodTerms::All, true);
}

std::vector<Eigen::Vector3d> nodeDisplacements(const RodModel& model, const Eigen::VectorXd& dofs) {
  std::vector<Eigen::Vector3d> u(model.nodes().size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const RodNode& n = model.nodes()[i];
    if (n.body < 0) {
      u[i] = dofs.segment<3>(n.dof);
    } else {
      const int dof = model.bodies()[n.body].dof;
      u[i] = dofs.segment<3>(dof) + Eigen::Vector3d(dofs.segment<3>(dof + 3)).cross(n.offset);
    }
  }
  return u;
}

Eigen::MatrixXd rigidMotions(const RodModel& model) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const RodNode& n : model.nodes()) c += n.rest;
  c /= static_cast<double>(model.nodes().size());
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(model.dofCount(), 6);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k);
    for (const RodNode& n : model.nodes())
      if (n.body < 0) {
        q.block<3, 1>(n.dof, k) = axis;
        q.block<3, 1>(n.dof, 3 + k) = axis.cross(n.rest - c);
      }
    for (const RodBody& b : model.bodies()) {
      q.block<3, 1>(b.dof, k) = axis;
      q.block<3, 1>(b.dof, 3 + k) = axis.cross(b.restCenter - c);
      q.block<3, 1>(b.dof + 3, 3 + k) = axis;
    }
    // A rigid rotation turns each material frame about its tangent by axis . t.
    for (const RodEdge& e : model.edges()) q(e.dof, 3 + k) = axis.dot(e.restTangent);
  }
  return q;
}

}  // namespace cw::core
