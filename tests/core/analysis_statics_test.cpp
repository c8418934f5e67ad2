#include "core/analysis/rod_statics.h"
#include "core/util/input_error.h"
#include "tests/core/analysis_networks.h"

#include <gtest/gtest.h>

using namespace cw::core;
using namespace cw::test;

namespace {

constexpr double kLength = 100.0;  // mm

/** A straight rod along x, clamped at x = 0 through a one-member junction (a rigid body that the
 *  support holds in position and rotation), optionally with a body at the tip for moments. */
struct Cantilever {
  RodModel model;
  int root = -1, tip = -1;

  explicit Cantilever(bool tipBody = false, int inputPoints = 201) {
    RodNetworkInput in;
    in.rodRadius = 0.5;
    in.curves.push_back(straightLine({0, 0, 0}, {kLength, 0, 0}, inputPoints));
    in.junctions.push_back({{{0, 0.0}}});
    if (tipBody) in.junctions.push_back({{{0, kLength}}});
    RodModelOptions opt;
    opt.segmentLength = kLength / 40.0;
    model = RodModel::build(in, opt);
    root = model.curves()[0].nodes.front();
    tip = model.curves()[0].nodes.back();
  }
};

/** Tip deflection of the inextensible elastica cantilever under a dead tip load P normal to it:
 *  EI phi'' = -P cos(phi), phi(0) = 0, phi'(L) = 0, by shooting on phi'(0) with RK4. */
double elasticaTipDeflection(double p, double ei, double length) {
  const int steps = 20000;
  const double ds = length / steps;
  const auto shoot = [&](double c, double* deflection) {
    double phi = 0.0, dphi = c, z = 0.0;
    const auto f = [&](double ph) { return -p / ei * std::cos(ph); };
    for (int i = 0; i < steps; ++i) {
      const double k1p = dphi, k1d = f(phi), k1z = std::sin(phi);
      const double k2p = dphi + 0.5 * ds * k1d, k2d = f(phi + 0.5 * ds * k1p), k2z = std::sin(phi + 0.5 * ds * k1p);
      const double k3p = dphi + 0.5 * ds * k2d, k3d = f(phi + 0.5 * ds * k2p), k3z = std::sin(phi + 0.5 * ds * k2p);
      const double k4p = dphi + ds * k3d, k4d = f(phi + ds * k3p), k4z = std::sin(phi + ds * k3p);
      phi += ds / 6.0 * (k1p + 2 * k2p + 2 * k3p + k4p);
      dphi += ds / 6.0 * (k1d + 2 * k2d + 2 * k3d + k4d);
      z += ds / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z);
    }
    if (deflection) *deflection = z;
    return dphi;
  };
  double lo = 0.0, hi = p * length / ei;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (shoot(mid, nullptr) < 0.0 ? lo : hi) = mid;
  }
  double z = 0.0;
  shoot(0.5 * (lo + hi), &z);
  return z;
}

}  // namespace

TEST(RodStatics, CantileverTipDeflectionMatchesBeamTheoryAt40Segments) {
  const Cantilever c;
  ASSERT_EQ(c.model.edges().size(), 40u);
  const double ei = c.model.bendingStiffness();
  EXPECT_NEAR(ei, 1700.0 * M_PI * std::pow(0.5, 4) / 4.0, 1e-9);
  const StaticSolver solver(c.model, {c.root});
  const double p = 1e-4;  // N: tip deflection 0.4 mm, well inside the linear range
  const double expected = p * std::pow(kLength, 3) / (3.0 * ei);
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 1, 0)}) {
    const std::vector<NodalLoad> loads{{c.tip, p * dir, Eigen::Vector3d::Zero()}};
    const auto sol = solver.solve(loads);
    ASSERT_TRUE(sol && sol->converged);
    const double deflection = (sol->state.positions[c.tip] - c.model.nodes()[c.tip].rest).dot(dir);
    EXPECT_NEAR(deflection, expected, 0.02 * expected);
    // The linear response agrees with the nonlinear solution for such a small load.
    const auto u = nodeDisplacements(c.model, solver.linearResponse(loads));
    EXPECT_NEAR(u[c.tip].dot(dir), deflection, 1e-3 * expected);
  }
}

TEST(RodStatics, LargeDeflectionFollowsTheElastica) {
  const Cantilever c;
  const double ei = c.model.bendingStiffness();
  const double p = 2.0 * ei / (kLength * kLength);  // P L^2 / EI = 2: tip drops by about 0.49 L
  const StaticSolver solver(c.model, {c.root});
  const std::vector<NodalLoad> loads{{c.tip, {0, 0, -p}, Eigen::Vector3d::Zero()}};
  const auto sol = solver.solve(loads);
  ASSERT_TRUE(sol && sol->converged);
  EXPECT_GT(sol->iterations, 2);  // genuinely nonlinear
  const double expected = elasticaTipDeflection(p, ei, kLength);
  EXPECT_GT(expected, 0.4 * kLength);
  EXPECT_NEAR(-sol->state.positions[c.tip].z(), expected, 0.01 * expected);
  // Inextensible to first order: the rod keeps its length.
  double length = 0.0;
  for (const RodEdge& e : c.model.edges()) length += (sol->state.positions[e.b] - sol->state.positions[e.a]).norm();
  EXPECT_NEAR(length, kLength, 1e-4 * kLength);
}

TEST(RodStatics, TwistStiffnessIsGJOverL) {
  const Cantilever c(/*tipBody=*/true);
  ASSERT_EQ(c.model.bodies().size(), 2u);
  const double gj = c.model.twistStiffness();
  EXPECT_NEAR(gj, 1700.0 / (2.0 * 1.4) * M_PI * std::pow(0.5, 4) / 2.0, 1e-9);
  const StaticSolver solver(c.model, {c.root});
  const int tipBody = c.model.nodes()[c.tip].body;
  for (const double torque : {1e-3, 0.4}) {  // small and about 0.67 rad
    const std::vector<NodalLoad> loads{{c.tip, Eigen::Vector3d::Zero(), {torque, 0, 0}}};
    const auto sol = solver.solve(loads);
    ASSERT_TRUE(sol && sol->converged);
    const Eigen::Matrix3d& r = sol->state.rotations[tipBody];
    const double angle = std::atan2(r(2, 1), r(1, 1));
    EXPECT_NEAR(torque / angle, gj / kLength, 1e-6 * gj / kLength);
    EXPECT_LT((sol->state.positions[c.tip] - c.model.nodes()[c.tip].rest).norm(), 1e-9);
  }
}

TEST(RodStatics, DefaultSupportsAreTheLowestFivePercent) {
  RodNetworkInput in;
  in.curves.push_back(circle({0, 0, 0}, {1, 0, 0}, 10.0, 200));  // upright ring in the y-z plane
  RodModelOptions opt;
  opt.segmentLength = 0.5;
  const RodModel m = RodModel::build(in, opt);
  const std::vector<int> s = defaultSupports(m);
  ASSERT_FALSE(s.empty());
  for (int n : s) EXPECT_LE(m.nodes()[n].rest.z(), -10.0 + 0.05 * 20.0 + 1e-9);
  int below = 0;
  for (const RodNode& n : m.nodes()) below += n.rest.z() <= -9.0 + 1e-9;
  EXPECT_EQ(static_cast<int>(s.size()), below);
  EXPECT_THROW(defaultSupports(m, Eigen::Vector3d::Zero()), InputError);
  EXPECT_THROW(defaultSupports(m, Eigen::Vector3d::UnitZ(), 0.0), InputError);
}

TEST(RodStatics, SupportsMustHoldTheNetwork) {
  const Cantilever c;
  EXPECT_THROW(StaticSolver(c.model, {}), InputError);
  EXPECT_THROW(StaticSolver(c.model, {c.tip}), InputError);  // a free node: the rod can swing about it
  const int mid = c.model.curves()[0].nodes[20];
  EXPECT_THROW(StaticSolver(c.model, {c.tip, mid}), InputError);  // can still spin about the axis
  EXPECT_THROW(StaticSolver(c.model, {999}), InputError);
  const StaticSolver ok(c.model, {c.root});
  const std::vector<NodalLoad> onSupport{{c.root, {0, 0, 1}, Eigen::Vector3d::Zero()}};
  EXPECT_THROW(ok.solve(onSupport), InputError);
}

TEST(RodStatics, CancellingStopsTheSolve) {
  const Cantilever c;
  const StaticSolver solver(c.model, {c.root});
  const double p = 2.0 * c.model.bendingStiffness() / (kLength * kLength);
  const std::vector<NodalLoad> loads{{c.tip, {0, 0, -p}, Eigen::Vector3d::Zero()}};
  int calls = 0;
  const auto sol = solver.solve(loads, {}, [&](double) { return ++calls < 2; });
  EXPECT_FALSE(sol.has_value());
  EXPECT_EQ(calls, 2);
}
