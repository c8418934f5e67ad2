// The surface chain rule (section 3.5, eq. 10): gradient and Hessian of every energy in the
// parametric DOFs (u, v per vertex, scales, sliding curve parameters) against finite
// differences through a curved surface, one energy at a time so no term hides another.
#include "core/mesh/mesh_import.h"
#include "core/mesh/sample_meshes.h"
#include "core/solver/analytic_surfaces.h"
#include "core/solver/curve_placement.h"
#include "core/solver/energies/segment_distance.h"
#include "core/solver/network_energy.h"
#include "core/solver/pack_sphere.h"
#include "core/solver/work_pool.h"
#include "tests/core/solver_test_support.h"
#include "tests/test_paths.h"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <sstream>

using namespace cw::core;
using Eigen::Vector3d;

namespace {

std::string sci(double v) {
  std::ostringstream s;
  s << std::scientific << v;
  return s.str();
}

struct Fixture {
  std::shared_ptr<const LimitSurface> limit;  // kept alive for a LimitSurfaceEmbedding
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
// state so every gradient is non-zero. `unit` is the length scale of the layout.
Fixture makeFixture(Fixture f, const SurfacePoint& ca, const Vector3d& dirA, const SurfacePoint& cb,
                    const Vector3d& dirB, double unit) {
  f.network = Network(f.surface->faceCount());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jig(-0.02, 0.02);
  std::vector<Eigen::Vector2d> closed = regularPolygon(7), open;
  for (auto& q : closed) q *= 1.0 + jig(rng);
  for (int i = 0; i < 6; ++i) open.emplace_back(i * 0.5, 0.3 * std::sin(i));
  EmbeddedCurve a = makeEmbeddedCurve(*f.surface, ca, dirA, closed, true, 0.15 * unit);
  EmbeddedCurve b = makeEmbeddedCurve(*f.surface, cb, dirB, open, false, 0.12 * unit);
  for (auto* c : {&a, &b})
    for (auto& q : c->points) {
      const Eigen::Vector2d step(jig(rng), jig(rng));
      q = inside(f.surface->trace(q, step).point);
    }
  a.scale = 0.14 * unit;
  a.targetScale = 0.17 * unit;
  b.scale = 0.13 * unit;
  b.targetScale = 0.11 * unit;
  f.network.addCurve(a);
  f.network.addCurve(b);
  // The barrier's range from the closest approach: d_min half of it, d_max three times it.
  auto positions = [&](const EmbeddedCurve& c) {
    std::vector<SurfaceEval> e(c.points.size());
    f.surface->evaluate(c.points, e);
    std::vector<Vector3d> x;
    for (const auto& q : e) x.push_back(q.x);
    return x;
  };
  const auto xa = positions(a), xb = positions(b);
  double closest = INFINITY;
  for (std::size_t i = 0; i < xa.size(); ++i)
    for (std::size_t j = 0; j + 1 < xb.size(); ++j)
      closest = std::min(closest, energy::segmentDistanceSquared(xa[i], xa[(i + 1) % xa.size()], xb[j], xb[j + 1], nullptr));
  closest = std::sqrt(closest);
  NetworkParameters p;
  p.rodRadius = closest;
  p.dMax = 3 * closest;
  p.connectionClearance = 0.0;
  f.network.setParameters(p);
  Connection c;
  c.curveA = 0;
  c.tA = 0.5 * (a.rest.arcLength[2] + a.rest.arcLength[3]);
  c.curveB = 1;
  c.tB = 0.5 * (b.rest.arcLength[1] + b.rest.arcLength[2]);
  c.angle = 1.0;
  c.slideA = c.slideB = true;
  f.network.addConnection(c);
  SurfaceEval e;
  f.surface->evaluate({&ca, 1}, {&e, 1});
  f.network.setPulls({{0, 0.3 * a.rest.arcLength[1] + 0.7 * a.rest.arcLength[2], e.x + 0.1 * unit * e.normal}});
  return f;
}

Fixture sphereFixture() {
  const ControlMesh mesh = makeIcosphere(1);
  Fixture f;
  f.surface = std::make_unique<ProjectedSphereSurface>(mesh, 1.0);
  return makeFixture(std::move(f), cw::test::sphereChartPoint(mesh, Vector3d(0.3, 0.2, 1.0)), Vector3d(1, 0, 0),
                     cw::test::sphereChartPoint(mesh, Vector3d(0.3, -0.2, 1.0)), Vector3d(-1, 0.3, 0), 1.0);
}

// The Loop limit surface of a coarse icosphere: curved, with valence-5 vertices.
Fixture loopSphereFixture() {
  const ControlMesh mesh = makeIcosphere(1);
  Fixture f;
  f.limit = std::make_shared<LimitSurface>(mesh);
  f.surface = std::make_unique<LimitSurfaceEmbedding>(*f.limit);
  return makeFixture(std::move(f), cw::test::sphereChartPoint(mesh, Vector3d(0.3, 0.2, 1.0)), Vector3d(1, 0, 0),
                     cw::test::sphereChartPoint(mesh, Vector3d(0.3, -0.2, 1.0)), Vector3d(-1, 0.3, 0), 0.8);
}

// The bunny's limit surface (valences 3 to 10).
Fixture bunnyFixture() {
  Fixture f;
  f.limit = std::make_shared<LimitSurface>(importMesh(cw::test::sampleFile("bunny.obj")).mesh);
  f.surface = std::make_unique<LimitSurfaceEmbedding>(*f.limit);
  const double unit = f.limit->scale() / 8;
  const SurfacePoint ca{1200, 0.3, 0.3};
  SurfaceEval e;
  f.surface->evaluate({&ca, 1}, {&e, 1});
  // The second curve starts a quarter unit away along x_u.
  const Eigen::Matrix<double, 3, 2> J = (Eigen::Matrix<double, 3, 2>() << e.xu, e.xv).finished();
  const Eigen::Vector2d dp = (J.transpose() * J).ldlt().solve(J.transpose() * (0.25 * unit * e.xu.normalized()));
  const SurfacePoint cb = f.surface->trace(ca, dp).point;
  return makeFixture(std::move(f), ca, e.xv, cb, -e.xv + 0.3 * e.xu, unit);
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
  const Network& network() const { return network_; }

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

TEST(SolverChainRule, FixturesExerciseEveryEnergy) {
  for (auto make : {&sphereFixture, &loopSphereFixture, &bunnyFixture}) {
    const Fixture f = make();
  const ChainRule c(f, Stiffness{});
  EXPECT_EQ(c.dofs(), 2 * 13 + 2 + 2);  // (u, v) per vertex, two scales, two sliding parameters
  const EnergyBreakdown e = NetworkEnergy(f.network, {0, 1}).evaluate(f.network, c.base(), c.frames(c.base()), c.pairs(), nullptr);
  for (double term : {e.bending, e.stretching, e.barrier, e.contact, e.tangent, e.pull, e.scale}) EXPECT_GT(term, 0);
  EXPECT_GT(e.minDistance, f.network.parameters().dMin());
  EXPECT_LT(e.minDistance, f.network.parameters().dMax);
  }
}

struct TermCase {
  const char* name;
  double Stiffness::*term;
  double mu;
};

struct SurfaceCase {
  const char* name;
  Fixture (*make)();
};

class SolverChainRuleTerm : public ::testing::TestWithParam<std::tuple<SurfaceCase, TermCase>> {};

TEST_P(SolverChainRuleTerm, GradientAndHessianMatchFiniteDifferences) {
  const auto& [surface, term] = GetParam();
  const Fixture f = surface.make();
  const Errors e = chainRuleErrors(f, only(term.term, term.mu));
  EXPECT_GT(e.gradientNorm, 0);
  EXPECT_LT(e.gradient, 1e-6);
  EXPECT_LT(e.hessian, 1e-6);
  if (std::string(term.name) != "bending") { EXPECT_LT(e.hessianWithRealNormal, 1e-6); }
  RecordProperty("gradient_error", sci(e.gradient));
  RecordProperty("hessian_error", sci(e.hessian));
  RecordProperty("hessian_error_with_true_normal", sci(e.hessianWithRealNormal));
}

INSTANTIATE_TEST_SUITE_P(
    EveryEnergyAndSurface, SolverChainRuleTerm,
    ::testing::Combine(::testing::Values(SurfaceCase{"ExactSphere", &sphereFixture},
                                         SurfaceCase{"LoopIcosphere", &loopSphereFixture},
                                         SurfaceCase{"LoopBunny", &bunnyFixture}),
                       ::testing::Values(TermCase{"bending", &Stiffness::bending, 5.0},
                                         TermCase{"stretching", &Stiffness::stretching, 1e3},
                                         TermCase{"barrier", &Stiffness::intersection, 1.0},
                                         TermCase{"contact", &Stiffness::contact, 1e7},
                                         TermCase{"tangent", &Stiffness::tangent, 100.0},
                                         TermCase{"pull", &Stiffness::pull, 1e3},
                                         TermCase{"scale", &Stiffness::scale, 100.0})),
    [](const auto& info) {
      return std::string(std::get<0>(info.param).name) + "_" + std::get<1>(info.param).name;
    });

namespace {

/** The whole symmetric Hessian of `E` at `s` under `model`, and its gradient into `g`. */
Eigen::MatrixXd fullHessian(NetworkEnergy& E, const ChainRule& c, const NetworkState& s,
                            const std::vector<VertexFrame>& frames, HessianModel model, Eigen::VectorXd& g) {
  HessianAssembler A;
  A.begin(E.layout(), frames, model);
  E.evaluate(c.network(), s, frames, c.pairs(), &A);
  A.finish();
  g = A.gradient();
  const Eigen::MatrixXd lower = Eigen::MatrixXd(A.lower());
  Eigen::MatrixXd full = lower + lower.transpose();
  full.diagonal() = lower.diagonal();
  return full;
}

}  // namespace

TEST(SolverChainRule, GaussNewtonSpringsDropOnlyTheSpringsSurfaceTermAndArePositiveSemidefinite) {
  // The solver's HessianModel: for the spring terms, J^T H J alone. Checked against the exact
  // assembly: unchanged gradients; the difference only on the vertices' own 2 x 2 blocks and
  // the sliding parameters' rows; for an open contact spring, exact is indefinite and
  // Gauss-Newton is not.
  const Fixture f = loopSphereFixture();
  for (const TermCase t : {TermCase{"contact", &Stiffness::contact, 1e7}, TermCase{"pull", &Stiffness::pull, 1e3},
                           TermCase{"bending", &Stiffness::bending, 5.0}}) {
    const ChainRule c(f, only(t.term, t.mu));
    NetworkEnergy E(c.network(), {0, 1});
    const NetworkState s = c.base();
    const auto frames = c.frames(s);
    auto assemble = [&](HessianModel model, Eigen::VectorXd& g) { return fullHessian(E, c, s, frames, model, g); };
    Eigen::VectorXd ge, gg;
    const Eigen::MatrixXd exact = assemble(HessianModel::Exact, ge), gn = assemble(HessianModel::SpringsGaussNewton, gg);
    EXPECT_EQ((ge - gg).norm(), 0.0) << t.name;
    Eigen::MatrixXd offBlocks = exact - gn;
    for (int v = 0; v < E.vertexCount(); ++v)
      if (const int d = E.layout().vertexDof[v]; d >= 0) offBlocks.block<2, 2>(d, d).setZero();
    for (int side = 0; side < 2; ++side)  // the contact's own terms in its sliding parameter
      if (const int d = E.layout().scalarDof[E.tScalar(0, side)]; d >= 0) {
        offBlocks.row(d).setZero();
        offBlocks.col(d).setZero();
      }
    EXPECT_EQ(offBlocks.norm(), 0.0) << t.name;
    const double minGn = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gn).eigenvalues().minCoeff();
    const double minExact = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(exact).eigenvalues().minCoeff();
    if (std::string(t.name) == "bending") {
      EXPECT_EQ((exact - gn).norm(), 0.0);  // not a spring: untouched
    } else {
      EXPECT_GT((exact - gn).norm(), 1e-6 * exact.norm()) << t.name;  // the term is really there...
      EXPECT_GT(minGn, -1e-9 * gn.norm()) << t.name;                 // ...and without it: no negative curvature
      if (std::string(t.name) == "contact") { EXPECT_LT(minExact, -1e-6 * exact.norm()); }
    }
    RecordProperty(std::string(t.name) + "_min_eigenvalue_exact", sci(minExact));
    RecordProperty(std::string(t.name) + "_min_eigenvalue_gauss_newton", sci(minGn));
  }
}

TEST(SolverChainRule, TheProjectedSurfaceTermOnlyAddsAPositiveSemidefinitePartToEachVertexBlock) {
  // ProjectedSurface = SpringsGaussNewton with each vertex's surface term S_v replaced by its
  // positive semidefinite part: the difference is psd(S_v) - S_v, the negated negative part,
  // on the vertex's own 2 x 2 block only. On the bunny (saddles and hollows) some S_v are
  // indefinite, so the difference is there, and it only raises the lowest eigenvalue.
  const Fixture f = bunnyFixture();
  for (const TermCase t : {TermCase{"stretching", &Stiffness::stretching, 1e3},
                           TermCase{"bending", &Stiffness::bending, 5.0}}) {
    const ChainRule c(f, only(t.term, t.mu));
    NetworkEnergy E(c.network(), {0, 1});
    const NetworkState s = c.base();
    const auto frames = c.frames(s);
    auto assemble = [&](HessianModel model, Eigen::VectorXd& g) { return fullHessian(E, c, s, frames, model, g); };
    Eigen::VectorXd gg, gp;
    const Eigen::MatrixXd gn = assemble(HessianModel::SpringsGaussNewton, gg);
    const Eigen::MatrixXd projected = assemble(HessianModel::ProjectedSurface, gp);
    EXPECT_EQ((gg - gp).norm(), 0.0) << t.name;
    Eigen::MatrixXd rest = projected - gn;
    int raised = 0;
    for (int v = 0; v < E.vertexCount(); ++v) {
      const int d = E.layout().vertexDof[v];
      if (d < 0) continue;
      const Eigen::Matrix2d D = rest.block<2, 2>(d, d);
      const double lowest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(D).eigenvalues().minCoeff();
      EXPECT_GT(lowest, -1e-9 * gn.norm()) << t.name << " vertex " << v;
      raised += D.norm() > 1e-9 * gn.norm();
      rest.block<2, 2>(d, d).setZero();
    }
    EXPECT_LT(rest.norm(), 1e-9 * gn.norm()) << t.name;
    EXPECT_GT(raised, 0) << t.name;
    const double minGn = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gn).eigenvalues().minCoeff();
    const double minProjected = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(projected).eigenvalues().minCoeff();
    EXPECT_GE(minProjected, minGn - 1e-9 * gn.norm()) << t.name;
  }
}

TEST(SolverChainRule, DroppedNormalCurvatureTermIsSmallAgainstTheBendingHessian) {
  // What leaving out dE/dn . d2n/dp2 costs, measured: the assembled bending Hessian against
  // finite differences of the exact gradient with the true normal.
  const Errors e = chainRuleErrors(loopSphereFixture(), only(&Stiffness::bending, 5.0));
  RecordProperty("relative_hessian_difference", sci(e.hessianWithRealNormal));
  EXPECT_GT(e.hessianWithRealNormal, 1e-9);  // the term is really there on a curved surface...
  EXPECT_LT(e.hessianWithRealNormal, 0.05);  // ...and small next to the rest of the Hessian
}

TEST(SolverChainRule, ReassemblingOnTheSamePatternGivesTheSameMatrix) {
  // The solver reuses the pattern (scatter positions replayed, 2 x 2 blocks written in place);
  // a fresh assembler searches everything. Both must agree, entry for entry.
  const Fixture f = loopSphereFixture();
  const ChainRule c(f, Stiffness{});
  NetworkEnergy E(f.network, {0, 1});
  const NetworkState s = c.base();
  const auto frames = c.frames(s);
  HessianAssembler reused;
  for (int pass = 0; pass < 3; ++pass) {
    reused.begin(E.layout(), frames);
    E.evaluate(f.network, s, frames, c.pairs(), &reused);
    EXPECT_EQ(reused.finish(), pass == 0);  // the pattern is built once
  }
  HessianAssembler fresh;
  fresh.begin(E.layout(), frames);
  E.evaluate(f.network, s, frames, c.pairs(), &fresh);
  fresh.finish();
  const Eigen::MatrixXd a = Eigen::MatrixXd(reused.lower()), b = Eigen::MatrixXd(fresh.lower());
  EXPECT_LT((a - b).norm(), 1e-12 * b.norm());
  EXPECT_LT((reused.gradient() - fresh.gradient()).norm(), 1e-12 * fresh.gradient().norm());
}

TEST(SolverChainRule, BendingShortcutMatchesTheGeneralChainRule) {
  // addBending (the chain rule from (e0, e1, n), written out) against addLocal on bending()'s
  // derivatives in (x0, x1, x2, n), term by term, with one vertex of a term pinned too.
  const Fixture f = loopSphereFixture();
  for (bool pinned : {false, true}) {
    Network net = f.network;
    if (pinned) net.addPin({0, 2, net.curves()[0].points[2]});
    const NetworkEnergy E(net, {0, 1});
    const NetworkState s = E.stateOf(net);
    std::vector<SurfaceEval> evals(s.points.size());
    f.surface->evaluate(s.points, evals);
    std::vector<VertexFrame> frames;
    for (const SurfaceEval& e : evals) frames.push_back(makeVertexFrame(e));
    const RestShape& rest = net.curves()[0].rest;
    const int n = rest.vertexCount();
    for (int i = 0; i < n; ++i) {
      const int a = (i + n - 1) % n, m = i, b = (i + 1) % n;
      HessianAssembler general, shortcut;
      general.begin(E.layout(), frames);
      shortcut.begin(E.layout(), frames);
      energy::Derivatives<12> d12;
      energy::Derivatives<9> d9;
      const double v12 = energy::bending(frames[a].x, frames[m].x, frames[b].x, frames[m].n, rest.curvatures[i] + 0.3,
                                         rest.voronoiLength(i), 5.0, &d12);
      const double v9 = energy::bendingInEdges(frames[a].x, frames[m].x, frames[b].x, frames[m].n,
                                               rest.curvatures[i] + 0.3, rest.voronoiLength(i), 5.0, &d9);
      EXPECT_EQ(v12, v9);
      const auto X = SlotKind::Position;
      const Slot slots[4] = {{X, a}, {X, m}, {X, b}, {SlotKind::Normal, m}};
      general.add(slots, 4, d12);
      shortcut.addBending(a, m, b, d9);
      general.finish();
      shortcut.finish();
      const Eigen::MatrixXd G = Eigen::MatrixXd(general.lower()), S = Eigen::MatrixXd(shortcut.lower());
      EXPECT_LT((G - S).norm(), 1e-12 * G.norm()) << "vertex " << i << (pinned ? " (pinned)" : "");
      EXPECT_LT((general.gradient() - shortcut.gradient()).norm(), 1e-12 * general.gradient().norm());
    }
  }
}

TEST(SolverChainRule, StretchingShortcutMatchesTheGeneralChainRule) {
  // addStretching (from the derivatives in r and s) against addLocal on stretching()'s
  // derivatives in (xa, xb, s), edge by edge, with a vertex pinned too.
  const Fixture f = loopSphereFixture();
  for (bool pinned : {false, true}) {
    Network net = f.network;
    if (pinned) net.addPin({1, 3, net.curves()[1].points[3]});
    const NetworkEnergy E(net, {0, 1});
    const NetworkState s = E.stateOf(net);
    std::vector<SurfaceEval> evals(s.points.size());
    f.surface->evaluate(s.points, evals);
    std::vector<VertexFrame> frames;
    for (const SurfaceEval& e : evals) frames.push_back(makeVertexFrame(e));
    for (int c = 0; c < 2; ++c) {
      const RestShape& rest = net.curves()[c].rest;
      for (int e = 0; e < rest.edgeCount(); ++e) {
        const int a = E.vertexBase(c) + rest.edgeStart(e), b = E.vertexBase(c) + rest.edgeEnd(e);
        HessianAssembler general, shortcut;
        general.begin(E.layout(), frames);
        shortcut.begin(E.layout(), frames);
        energy::Derivatives<7> d7;
        energy::StretchingParts parts;
        const double L = 0.8 * rest.edgeLengths[e], mu = 1e3;
        const double v7 = energy::stretching(frames[a].x, frames[b].x, s.scales[c], L, mu, &d7);
        ASSERT_TRUE(energy::stretchingParts(frames[a].x, frames[b].x, s.scales[c], L, mu, parts));
        EXPECT_EQ(v7, parts.value);
        const Slot slots[3] = {{SlotKind::Position, a}, {SlotKind::Position, b}, {SlotKind::Scalar, E.scaleScalar(c)}};
        general.add(slots, 3, d7);
        shortcut.addStretching(a, b, E.scaleScalar(c), parts);
        general.finish();
        shortcut.finish();
        const Eigen::MatrixXd G = Eigen::MatrixXd(general.lower()), S = Eigen::MatrixXd(shortcut.lower());
        EXPECT_LT((G - S).norm(), 1e-12 * G.norm()) << "curve " << c << " edge " << e;
        EXPECT_LT((general.gradient() - shortcut.gradient()).norm(), 1e-12 * general.gradient().norm());
      }
    }
  }
}

/** The 13 circles of pack-sphere grown for 150 steps, until they touch (barrier terms), with
 *  everything an assembly at that state needs. */
struct TouchingCircles {
  PackSphereSetup set;
  std::vector<int> all;
  Network net{0};
  std::vector<VertexFrame> frames;
  std::vector<Vector3d> x;

  TouchingCircles() {
    PackSphereOptions o;
    o.curves = 13;
    set = makePackSphere(o);
    for (int i = 0; i < o.curves; ++i) all.push_back(i);
    SolverSettings serial;
    serial.threads = 1;
    NetworkSolver solver(*set.surface, set.network, all, serial);
    solver.run(150);
    net = solver.network();
  }
  /** The state of `E` (built on net) with its frames, positions and candidate pairs. */
  std::vector<EdgePair> prepare(const NetworkEnergy& E, NetworkState& s) {
    s = E.stateOf(net);
    std::vector<SurfaceEval> evals(s.points.size());
    set.surface->evaluate(s.points, evals);
    for (const SurfaceEval& e : evals) frames.push_back(makeVertexFrame(e)), x.push_back(e.x);
    return findEdgePairs(E.edges(), x, x, 0.5 * net.parameters().dMax, {}, E.exemptions(net, s, x, {}));
  }
};

TEST(SolverChainRule, AssemblyInParallelChunksEqualsSerial) {
  // The circles of pack-sphere grown until they touch (barrier terms): each chunk of curves on
  // its own assembler lane, on two threads, against one thread; first assembly (positions
  // searched and recorded) and second (replayed).
  TouchingCircles c;
  const Network& net = c.net;
  const NetworkEnergy E(net, c.all);
  EXPECT_GT(E.chunkCount(), 1);
  NetworkState s;
  const std::vector<EdgePair> pairs = c.prepare(E, s);
  const std::vector<VertexFrame>& frames = c.frames;
  WorkPool pool(2);
  HessianAssembler one, two;
  for (int pass = 0; pass < 2; ++pass) {
    one.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
    two.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
    const EnergyBreakdown e1 = E.evaluate(net, s, frames, pairs, &one);
    const EnergyBreakdown e2 = E.evaluate(net, s, frames, pairs, &two, &pool);
    EXPECT_EQ(one.finish(), pass == 0);
    EXPECT_EQ(two.finish(), pass == 0);
    EXPECT_GT(e1.barrier, 0);
    EXPECT_EQ(e1.total(), e2.total());
    EXPECT_EQ(E.evaluate(net, s, frames, pairs, nullptr, &pool).total(), e1.total());
    EXPECT_EQ(one.gradient(), two.gradient());
    EXPECT_EQ(Eigen::MatrixXd(one.lower()), Eigen::MatrixXd(two.lower()));
  }
}

TEST(SolverChainRule, ShallowPairsOutsideThePatternGiveTheirGradientButNotTheirHessian) {
  // A shallow pair (NetworkEnergy::kShallowPairGap), whose entries the pattern does not hold,
  // adds its energy and gradient only; the deeper pairs' entries join the pattern. The
  // energy and gradient are those of a full assembly.
  TouchingCircles c;
  const Network& net = c.net;
  const NetworkEnergy E(net, c.all);
  NetworkState s;
  const std::vector<EdgePair> pairs = c.prepare(E, s);
  const std::vector<VertexFrame>& frames = c.frames;
  std::vector<std::array<Slot, 4>> shallow, deep;
  E.couplingPattern(net, s, c.x, pairs, [&](const Slot* slots, int n, bool isShallow) {
    if (n == 4) (isShallow ? shallow : deep).push_back({slots[0], slots[1], slots[2], slots[3]});
  });
  ASSERT_FALSE(shallow.empty());
  ASSERT_FALSE(deep.empty());

  HessianAssembler lagged, full;
  lagged.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  E.evaluate(net, s, frames, pairs, &lagged, nullptr, NetworkEnergy::Terms::Curves);
  lagged.finish();  // the curves' own pattern, no pair in it
  lagged.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  const EnergyBreakdown e = E.evaluate(net, s, frames, pairs, &lagged);
  lagged.finish();
  // Every term reserved first, as the solver does once a term that needs its Hessian is missing.
  full.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  E.evaluate(net, s, frames, pairs, &full, nullptr, NetworkEnergy::Terms::Curves);
  full.finish();
  E.couplingPattern(net, s, c.x, pairs, [&](const Slot* slots, int n, bool) { full.reserve(slots, n); });
  full.commitPattern();
  full.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  E.evaluate(net, s, frames, pairs, &full);
  EXPECT_FALSE(full.finish());
  EXPECT_EQ(e.total(), E.evaluate(net, s, frames, pairs, nullptr).total());
  EXPECT_LE((lagged.gradient() - full.gradient()).lpNorm<Eigen::Infinity>(),
            1e-13 * full.gradient().lpNorm<Eigen::Infinity>());
  for (const auto& p : deep) EXPECT_TRUE(lagged.covers(p.data(), 4));
  EXPECT_TRUE(std::any_of(shallow.begin(), shallow.end(), [&](const auto& p) { return !lagged.covers(p.data(), 4); }));
  for (const auto& p : shallow) EXPECT_TRUE(full.covers(p.data(), 4));
  // The shallow pairs' Hessians are what the lagged assembly leaves out.
  const Eigen::MatrixXd a(lagged.lower()), b(full.lower());
  EXPECT_GT((b - a).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SolverChainRule, TheReservedCouplingPatternHoldsTheNextAssembly) {
  // The solver reserves the next Hessian's pattern when a step is accepted and analyses it
  // before the assembly: the coupling terms (here the barrier pairs of touching circles) must
  // then find every entry in place, and the values must be those of a fresh assembly.
  TouchingCircles c;
  const Network& net = c.net;
  const NetworkEnergy E(net, c.all);
  NetworkState s;
  const std::vector<EdgePair> pairs = c.prepare(E, s);
  const std::vector<VertexFrame>& frames = c.frames;
  const std::vector<Vector3d>& x = c.x;
  HessianAssembler reserved, fresh;
  reserved.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  E.evaluate(net, s, frames, pairs, &reserved, nullptr, NetworkEnergy::Terms::Curves);
  reserved.finish();
  int terms = 0;
  E.couplingPattern(net, s, x, pairs, [&](const Slot* slots, int n, bool) { reserved.reserve(slots, n), ++terms; });
  EXPECT_GT(terms, 0);
  EXPECT_TRUE(reserved.hasPendingEntries());
  EXPECT_TRUE(reserved.commitPattern());
  reserved.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  fresh.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  const EnergyBreakdown e = E.evaluate(net, s, frames, pairs, &reserved);
  EXPECT_GT(e.barrier, 0);
  EXPECT_FALSE(reserved.hasPendingEntries());
  EXPECT_FALSE(reserved.finish());  // nothing outside the reserved pattern
  // A fresh assembler with every coupling term reserved up front (without, it would leave the
  // shallow pairs' Hessians out: see the test above).
  E.couplingPattern(net, s, x, pairs, [&](const Slot* slots, int n, bool) { fresh.reserve(slots, n); });
  fresh.commitPattern();
  fresh.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  E.evaluate(net, s, frames, pairs, &fresh);
  fresh.finish();
  // Equal up to the order in which entries met outside the pattern are summed.
  const Eigen::MatrixXd a(reserved.lower()), b(fresh.lower());
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-13 * b.cwiseAbs().maxCoeff());
  EXPECT_LE((reserved.gradient() - fresh.gradient()).lpNorm<Eigen::Infinity>(),
            1e-13 * fresh.gradient().lpNorm<Eigen::Infinity>());
}
