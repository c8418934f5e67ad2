// The surface chain rule (section 3.5, eq. 10): gradient and Hessian of every energy in the
// parametric DOFs (u, v per vertex, scales, sliding curve parameters) against finite
// differences through a curved surface, one energy at a time so no term hides another.
#include "core/mesh/sample_meshes.h"
#include "core/solver/analytic_surfaces.h"
#include "core/solver/curve_placement.h"
#include "core/solver/network_energy.h"
#include "tests/core/solver_test_support.h"

#include <gtest/gtest.h>
#include <random>

using namespace cw::core;
using Eigen::Vector3d;

namespace {

struct Fixture {
  std::unique_ptr<EmbeddingSurface> surface;
  Network network{1};
};

// Keeps a point at least `margin` inside its triangle, so finite differences stay in the face.
SurfacePoint inside(SurfacePoint p, double margin = 1e-3) {
  p.u = std::max(p.u, margin);
  p.v = std::max(p.v, margin);
  const double excess = p.u + p.v - (1 - margin);
  if (excess > 0) p.u -= excess / 2, p.v -= excess / 2;
  return p;
}

// Two curves close together (the barrier sees them), one open and one closed, connected with
// sliding parameters and a target angle, with a pull and scale targets, jiggled off their rest
// state so every gradient is non-zero.
Fixture sphereFixture() {
  Fixture f;
  const ControlMesh mesh = makeIcosphere(1);
  f.surface = std::make_unique<ProjectedSphereSurface>(mesh, 1.0);
  f.network = Network(mesh.faceCount());
  NetworkParameters p;
  p.rodRadius = 0.02;
  p.dMax = 0.25;
  p.connectionClearance = 0.0;
  f.network.setParameters(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jig(-0.02, 0.02);
  std::vector<Eigen::Vector2d> closed = regularPolygon(7), open;
  for (auto& q : closed) q *= 1.0 + jig(rng);
  for (int i = 0; i < 6; ++i) open.emplace_back(i * 0.5, 0.3 * std::sin(i));
  const SurfacePoint ca = cw::test::sphereChartPoint(mesh, Vector3d(0.3, 0.2, 1.0));
  const SurfacePoint cb = cw::test::sphereChartPoint(mesh, Vector3d(0.3, -0.2, 1.0));
  EmbeddedCurve a = makeEmbeddedCurve(*f.surface, ca, Vector3d(1, 0, 0), closed, true, 0.15);
  EmbeddedCurve b = makeEmbeddedCurve(*f.surface, cb, Vector3d(-1, 0.3, 0), open, false, 0.12);
  for (auto* c : {&a, &b})
    for (auto& q : c->points) {
      const Eigen::Vector2d step(jig(rng), jig(rng));
      q = inside(f.surface->trace(q, step).point);
    }
  a.scale = 0.14;
  a.targetScale = 0.17;
  b.scale = 0.13;
  b.targetScale = 0.11;
  f.network.addCurve(a);
  f.network.addCurve(b);
  Connection c;
  c.curveA = 0;
  c.tA = 0.5 * (a.rest.arcLength[2] + a.rest.arcLength[3]);
  c.curveB = 1;
  c.tB = 0.5 * (b.rest.arcLength[1] + b.rest.arcLength[2]);
  c.angle = 1.0;
  c.slideA = c.slideB = true;
  f.network.addConnection(c);
  f.network.setPulls({{0, 0.3 * a.rest.arcLength[1] + 0.7 * a.rest.arcLength[2], Vector3d(0.4, 0.3, 0.9)}});
  return f;
}

struct Evaluation {
  double value = 0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
};

class ChainRule {
public:
  ChainRule(const Fixture& f, const Stiffness& s) : surface_(*f.surface), network_(f.network), energy_(network_, {0, 1}) {
    NetworkParameters p = network_.parameters();
    p.stiffness = s;
    network_.setParameters(p);
    base_ = energy_.stateOf(network_);
    baseFrames_ = frames(base_);
    std::vector<Vector3d> x;
    for (const auto& fr : baseFrames_) x.push_back(fr.x);
    // A fixed candidate list (generous margin): the energy is then one smooth function.
    pairs_ = findEdgePairs(energy_.edges(), x, x, p.dMax, {}, energy_.exemptions(network_, base_, x, {}));
  }

  int dofs() const { return energy_.layout().dofCount; }
  const NetworkState& base() const { return base_; }
  const std::vector<EdgePair>& pairs() const { return pairs_; }

  // The state with DOF i moved by h.
  NetworkState moved(int i, double h) const {
    NetworkState s = base_;
    const DofLayout& L = energy_.layout();
    for (std::size_t v = 0; v < L.vertexDof.size(); ++v) {
      if (L.vertexDof[v] == i) s.points[v].u += h;
      if (L.vertexDof[v] >= 0 && L.vertexDof[v] + 1 == i) s.points[v].v += h;
    }
    for (std::size_t k = 0; k < L.scalarDof.size(); ++k)
      if (L.scalarDof[k] == i) {
        if (int(k) < network_.curveCount())
          s.scales[k] += h;
        else
          s.t[k - network_.curveCount()] += h;
      }
    return s;
  }

  std::vector<VertexFrame> frames(const NetworkState& s) const {
    std::vector<SurfaceEval> e(s.points.size());
    surface_.evaluate(s.points, e);
    std::vector<VertexFrame> f;
    for (const auto& x : e) f.push_back(makeVertexFrame(x));
    return f;
  }

  // Frames with the normal replaced by its linearisation about the base state,
  // n(p0) + N(p0) (p - p0): the one term the chain rule drops (dE/dn . d2n/dp2) is then 0.
  std::vector<VertexFrame> linearNormalFrames(const NetworkState& s) const {
    std::vector<VertexFrame> f = frames(s);
    for (std::size_t v = 0; v < f.size(); ++v) {
      const Eigen::Vector2d dp(s.points[v].u - base_.points[v].u, s.points[v].v - base_.points[v].v);
      f[v].n = baseFrames_[v].n + baseFrames_[v].N * dp;
      f[v].N = baseFrames_[v].N;
    }
    return f;
  }

  Evaluation evaluate(const NetworkState& s, const std::vector<VertexFrame>& f) const {
    HessianAssembler A;
    A.begin(energy_.layout(), f);
    Evaluation e;
    e.value = energy_.evaluate(network_, s, f, pairs_, &A).total();
    A.finish();
    e.gradient = A.gradient();
    const Eigen::MatrixXd lower = Eigen::MatrixXd(A.lower());
    e.hessian = lower + lower.transpose();
    e.hessian.diagonal() = lower.diagonal();
    return e;
  }

private:
  const EmbeddingSurface& surface_;
  Network network_;
  NetworkEnergy energy_;
  NetworkState base_;
  std::vector<VertexFrame> baseFrames_;
  std::vector<EdgePair> pairs_;
};

struct Errors {
  double gradient, hessian, hessianWithRealNormal, gradientNorm;
};

Errors chainRuleErrors(const Fixture& f, const Stiffness& s) {
  const ChainRule c(f, s);
  const double h = 1e-6;
  const Evaluation at = c.evaluate(c.base(), c.frames(c.base()));
  Eigen::VectorXd g(c.dofs());
  Eigen::MatrixXd H(c.dofs(), c.dofs()), Hreal(c.dofs(), c.dofs());
  for (int i = 0; i < c.dofs(); ++i) {
    const NetworkState p = c.moved(i, h), m = c.moved(i, -h);
    const Evaluation ep = c.evaluate(p, c.frames(p)), em = c.evaluate(m, c.frames(m));
    g(i) = (ep.value - em.value) / (2 * h);
    Hreal.col(i) = (ep.gradient - em.gradient) / (2 * h);
    H.col(i) = (c.evaluate(p, c.linearNormalFrames(p)).gradient - c.evaluate(m, c.linearNormalFrames(m)).gradient) / (2 * h);
  }
  return {(g - at.gradient).norm() / at.gradient.norm(), (H - at.hessian).norm() / at.hessian.norm(),
          (Hreal - at.hessian).norm() / at.hessian.norm(), at.gradient.norm()};
}

Stiffness only(double Stiffness::*term, double value) {
  Stiffness s{0, 0, 0, 0, 0, 0, 0};
  s.*term = value;
  return s;
}

}  // namespace

TEST(SolverChainRule, FixtureExercisesEveryEnergy) {
  const Fixture f = sphereFixture();
  const ChainRule c(f, Stiffness{});
  EXPECT_EQ(c.dofs(), 2 * 13 + 2 + 2);  // (u, v) per vertex, two scales, two sliding parameters
  const EnergyBreakdown e = NetworkEnergy(f.network, {0, 1}).evaluate(f.network, c.base(), c.frames(c.base()), c.pairs(), nullptr);
  for (double term : {e.bending, e.stretching, e.barrier, e.contact, e.tangent, e.pull, e.scale}) EXPECT_GT(term, 0);
  EXPECT_GT(e.minDistance, f.network.parameters().dMin());
  EXPECT_LT(e.minDistance, f.network.parameters().dMax);
}

struct TermCase {
  const char* name;
  double Stiffness::*term;
  double mu;
};

class SolverChainRuleTerm : public ::testing::TestWithParam<TermCase> {};

TEST_P(SolverChainRuleTerm, GradientAndHessianMatchFiniteDifferencesThroughTheSphere) {
  const Errors e = chainRuleErrors(sphereFixture(), only(GetParam().term, GetParam().mu));
  EXPECT_GT(e.gradientNorm, 0);
  EXPECT_LT(e.gradient, 1e-6);
  EXPECT_LT(e.hessian, 1e-6);
  if (std::string(GetParam().name) != "bending") EXPECT_LT(e.hessianWithRealNormal, 1e-6);
  RecordProperty("hessian_error_with_true_normal", std::to_string(e.hessianWithRealNormal));
}

INSTANTIATE_TEST_SUITE_P(EveryEnergy, SolverChainRuleTerm,
                         ::testing::Values(TermCase{"bending", &Stiffness::bending, 5.0},
                                           TermCase{"stretching", &Stiffness::stretching, 1e3},
                                           TermCase{"barrier", &Stiffness::intersection, 1.0},
                                           TermCase{"contact", &Stiffness::contact, 1e7},
                                           TermCase{"tangent", &Stiffness::tangent, 100.0},
                                           TermCase{"pull", &Stiffness::pull, 1e3},
                                           TermCase{"scale", &Stiffness::scale, 100.0}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(SolverChainRule, DroppedNormalCurvatureTermIsSmallAgainstTheBendingHessian) {
  // What leaving out dE/dn . d2n/dp2 costs, measured: the assembled bending Hessian against
  // finite differences of the exact gradient with the true normal.
  const Errors e = chainRuleErrors(sphereFixture(), only(&Stiffness::bending, 5.0));
  RecordProperty("relative_hessian_difference", std::to_string(e.hessianWithRealNormal));
  EXPECT_GT(e.hessianWithRealNormal, 1e-9);  // the term is really there on a curved surface...
  EXPECT_LT(e.hessianWithRealNormal, 0.05);  // ...and small next to the rest of the Hessian
}
