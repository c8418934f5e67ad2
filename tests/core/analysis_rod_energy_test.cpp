#include "core/analysis/rod_energy.h"
#include "core/util/input_error.h"
#include "tests/core/analysis_networks.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <random>

using namespace cw::core;
using namespace cw::test;

namespace {

/** A random DOF increment: positions by up to `dx` mm, rotations and twists by up to `da`. */
Eigen::VectorXd randomIncrement(const RodModel& m, double dx, double da, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd d(m.dofCount());
  for (const RodNode& n : m.nodes())
    if (n.dof >= 0)
      for (int k = 0; k < 3; ++k) d[n.dof + k] = dx * u(rng);
  for (const RodEdge& e : m.edges()) d[e.dof] = da * u(rng);
  for (const RodBody& b : m.bodies())
    for (int k = 0; k < 3; ++k) {
      d[b.dof + k] = dx * u(rng);
      d[b.dof + 3 + k] = da * u(rng);
    }
  return d;
}

class RodEnergyTest : public ::testing::Test {
protected:
  void SetUp() override {
    RodModelOptions opt;
    opt.segmentLength = 1.5;
    opt.fuseContacts = false;
    model = RodModel::build(derivativeNetwork(), opt);
  }
  RodModel model;
};

/** The rest state turned and moved as a whole: every strain as at rest, every rod turned. */
RodState rigidlyMoved(const RodModel& model) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  RodState s = restState(model);
  for (auto& x : s.positions) x = R * x + Eigen::Vector3d(3, -1, 2);
  for (auto& c : s.centers) c = R * c + Eigen::Vector3d(3, -1, 2);
  for (auto& q : s.rotations) q = R;
  for (auto& v : s.tangents) v = R * v;
  for (auto& v : s.directors) v = R * v;
  return s;
}

double largestEntry(const Eigen::SparseMatrix<double>& m) { return Eigen::MatrixXd(m).cwiseAbs().maxCoeff(); }

}  // namespace

TEST_F(RodEnergyTest, NetworkHasBodiesWithOffsetsAndAllElementKinds) {
  ASSERT_EQ(model.bodies().size(), 3u);
  int withOffset = 0;
  for (const RodNode& n : model.nodes())
    if (n.body >= 0 && n.offset.norm() > 0.1) ++withOffset;
  EXPECT_GE(withOffset, 4);  // the derivative checks must exercise the body arms
  EXPECT_EQ(model.bodies()[1].nodes.size(), 3u);
  int bodySides = 0;
  for (const BendTwistElement& e : model.bendTwistElements()) bodySides += (e.a.body >= 0) + (e.b.body >= 0);
  // Two through-curves at body 0 (4 sides), three at body 1 (6), one rod end at the anchor (1).
  EXPECT_EQ(bodySides, 11);
}

TEST_F(RodEnergyTest, RestStateIsStressFree) {
  Eigen::VectorXd g;
  const double e = rodEnergy(model, restState(model), {}, &g);
  EXPECT_LT(std::abs(e), 1e-20);
  EXPECT_LT(g.lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST_F(RodEnergyTest, GradientMatchesFiniteDifferences) {
  const RodState s = applyIncrement(model, restState(model), randomIncrement(model, 0.05, 0.03, 1));
  const Eigen::VectorXd d0 = randomIncrement(model, 0.01, 0.01, 2);  // away from the chart origin too
  Eigen::VectorXd g;
  rodEnergy(model, s, d0, &g);
  ASSERT_GT(g.lpNorm<Eigen::Infinity>(), 1.0);
  const double h = 1e-6;
  double worst = 0.0;
  for (int j = 0; j < model.dofCount(); ++j) {
    Eigen::VectorXd dp = d0, dm = d0;
    dp[j] += h;
    dm[j] -= h;
    const double fd = (rodEnergy(model, s, dp) - rodEnergy(model, s, dm)) / (2.0 * h);
    worst = std::max(worst, std::abs(fd - g[j]));
  }
  EXPECT_LT(worst, 1e-6 * g.lpNorm<Eigen::Infinity>());
}

TEST_F(RodEnergyTest, HandDerivedGradientMatchesForwardAutomaticDifferentiation) {
  // The gradient alone takes the hand-derived reverse passes through the bend-twist strains and
  // the stretching; with the exact Hessian the bend-twist gradient comes from forward AD of the
  // element energies. Independent derivations, equal to rounding.
  const RodState s = applyIncrement(model, restState(model), randomIncrement(model, 0.05, 0.03, 11));
  for (const Eigen::VectorXd& d0 : {Eigen::VectorXd(Eigen::VectorXd::Zero(model.dofCount())),
                                    Eigen::VectorXd(randomIncrement(model, 0.01, 0.01, 12))}) {
    Eigen::VectorXd hand, forward;
    Eigen::SparseMatrix<double> H;
    const double e = rodEnergy(model, s, d0, &hand);
    const double eForward = rodEnergy(model, s, d0, &forward, &H);
    ASSERT_GT(hand.lpNorm<Eigen::Infinity>(), 1.0);
    EXPECT_LT((hand - forward).lpNorm<Eigen::Infinity>(), 1e-11 * hand.lpNorm<Eigen::Infinity>());
    EXPECT_NEAR(e, eForward, 1e-12 * std::abs(e));
  }
}

TEST_F(RodEnergyTest, HessianMatchesFiniteDifferencesOfTheGradient) {
  const RodState s = applyIncrement(model, restState(model), randomIncrement(model, 0.05, 0.03, 3));
  for (const Eigen::VectorXd& d0 : {Eigen::VectorXd(Eigen::VectorXd::Zero(model.dofCount())),
                                    Eigen::VectorXd(randomIncrement(model, 0.01, 0.01, 4))}) {
    Eigen::SparseMatrix<double> H;
    rodEnergy(model, s, d0, nullptr, &H);
    const Eigen::MatrixXd Hd(H);
    EXPECT_LT((Hd - Hd.transpose()).cwiseAbs().maxCoeff(), 1e-9 * Hd.cwiseAbs().maxCoeff());
    const double h = 1e-6;
    double worst = 0.0;
    for (int j = 0; j < model.dofCount(); ++j) {
      Eigen::VectorXd dp = d0, dm = d0, gp, gm;
      dp[j] += h;
      dm[j] -= h;
      rodEnergy(model, s, dp, &gp);
      rodEnergy(model, s, dm, &gm);
      worst = std::max(worst, ((gp - gm) / (2.0 * h) - Hd.col(j)).lpNorm<Eigen::Infinity>());
    }
    EXPECT_LT(worst, 1e-6 * Hd.cwiseAbs().maxCoeff());
  }
}

TEST_F(RodEnergyTest, RestHessianIsPositiveSemidefiniteWithTheRigidMotionsAsNullSpace) {
  Eigen::SparseMatrix<double> H;
  rodEnergy(model, restState(model), {}, nullptr, &H);
  const Eigen::MatrixXd Hd(H);
  const Eigen::MatrixXd q = rigidMotions(model);
  const double scale = Hd.cwiseAbs().maxCoeff();
  for (int k = 0; k < 6; ++k) EXPECT_LT((Hd * q.col(k)).lpNorm<Eigen::Infinity>(), 1e-9 * scale * q.col(k).norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Hd);
  const Eigen::VectorXd ev = eig.eigenvalues();
  EXPECT_GT(ev[0], -1e-9 * scale);
  int zeros = 0;
  for (int i = 0; i < ev.size(); ++i) zeros += ev[i] < 1e-9 * scale;
  EXPECT_EQ(zeros, 6);
}

TEST_F(RodEnergyTest, FiniteRigidRotationCostsNothing) {
  // Rotate and translate the rest state as a whole: positions, frames and body rotations.
  const RodState s = rigidlyMoved(model);
  Eigen::VectorXd g;
  EXPECT_LT(std::abs(rodEnergy(model, s, {}, &g)), 1e-18);
  EXPECT_LT(g.lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST_F(RodEnergyTest, ApplyingAnIncrementMatchesTheChart) {
  // E(state (+) d) evaluated through the chart must equal the energy of the updated state.
  const RodState s = applyIncrement(model, restState(model), randomIncrement(model, 0.05, 0.03, 5));
  const Eigen::VectorXd d = randomIncrement(model, 0.02, 0.02, 6);
  const double viaChart = rodEnergy(model, s, d);
  const double viaState = rodEnergy(model, applyIncrement(model, s, d), {});
  EXPECT_NEAR(viaChart, viaState, 1e-10 * std::abs(viaChart));
}

TEST_F(RodEnergyTest, LoadsEnterThePotential) {
  const RodState s = restState(model);
  const int freeNode = model.curves()[0].nodes[5];
  const int anchored = model.bodies()[2].nodes[0];
  std::vector<NodalLoad> loads{{freeNode, {0.1, 0.2, -0.3}, Eigen::Vector3d::Zero()}, {anchored, {0.0, 0.5, 0.0}, {1.0, 0.0, 2.0}}};
  Eigen::VectorXd g;
  rodPotential(model, s, {}, loads, &g);
  const RodNode& nf = model.nodes()[freeNode];
  EXPECT_TRUE(g.segment<3>(nf.dof).isApprox(-loads[0].force));
  const RodBody& b = model.bodies()[2];
  EXPECT_TRUE(g.segment<3>(b.dof).isApprox(-loads[1].force));
  const Eigen::Vector3d arm = model.nodes()[anchored].offset;
  EXPECT_TRUE(g.segment<3>(b.dof + 3).isApprox(-(loads[1].moment + arm.cross(loads[1].force)), 1e-12));
  std::vector<NodalLoad> bad{{freeNode, Eigen::Vector3d::Zero(), {1, 0, 0}}};
  EXPECT_THROW(rodPotential(model, s, {}, bad), InputError);
}

TEST_F(RodEnergyTest, GaussNewtonTangentIsExactWhereverTheStrainsAreAtRest) {
  // At rest and at any rigid motion of it the bending and twisting strains are those of rest,
  // so the terms Gauss-Newton leaves out vanish. The loads' Hessian (of a body's arm) is kept.
  const int anchored = model.bodies()[2].nodes[0];
  const std::vector<NodalLoad> loads{{anchored, {0.0, 0.5, -0.2}, Eigen::Vector3d::Zero()}};
  for (const RodState& s : {restState(model), rigidlyMoved(model)}) {
    Eigen::SparseMatrix<double> exact, gaussNewton;
    rodPotential(model, s, {}, loads, nullptr, &exact);
    rodGaussNewtonHessian(model, s, loads, gaussNewton);
    EXPECT_LT(largestEntry(exact - gaussNewton), 1e-9 * largestEntry(exact));
  }
}

TEST_F(RodEnergyTest, GaussNewtonTangentLeavesOutOnlyTermsOfTheStrainChange) {
  // Bent by a small t d, the left-out terms are the strain changes (linear in t) times the
  // strains' second derivatives: halving t halves the difference from the exact Hessian.
  const Eigen::VectorXd d = randomIncrement(model, 0.05, 0.03, 7);
  double difference[2];
  for (int k = 0; k < 2; ++k) {
    const RodState s = applyIncrement(model, restState(model), (k == 0 ? 0.1 : 0.05) * d);
    Eigen::SparseMatrix<double> exact, gaussNewton;
    rodEnergy(model, s, {}, nullptr, &exact);
    rodGaussNewtonHessian(model, s, {}, gaussNewton);
    difference[k] = largestEntry(exact - gaussNewton);
    EXPECT_GT(difference[k], 1e-6 * largestEntry(exact));  // not exact away from rest
    EXPECT_LT(difference[k], 0.05 * largestEntry(exact));
  }
  EXPECT_NEAR(difference[1] / difference[0], 0.5, 0.05);
}

TEST_F(RodEnergyTest, WithoutElasticTermsThePotentialIsTheLoadsAlone) {
  const RodState s = applyIncrement(model, restState(model), randomIncrement(model, 0.05, 0.03, 8));
  const Eigen::VectorXd d = randomIncrement(model, 0.01, 0.01, 9);
  const int anchored = model.bodies()[2].nodes[0];
  const std::vector<NodalLoad> loads{{model.curves()[0].nodes[5], {0.1, 0.2, -0.3}, Eigen::Vector3d::Zero()},
                                     {anchored, {0.0, 0.5, 0.0}, {1.0, 0.0, 2.0}}};
  Eigen::VectorXd all, elastic, loadsOnly;
  const double pAll = rodPotential(model, s, d, loads, &all);
  const double pElastic = rodEnergy(model, s, d, &elastic);
  const double pLoads = rodPotential(model, s, d, loads, &loadsOnly, nullptr, RodTerms::None);
  EXPECT_NE(pLoads, 0.0);
  EXPECT_NEAR(pLoads, pAll - pElastic, 1e-12 * std::abs(pAll));
  EXPECT_LT((loadsOnly - (all - elastic)).lpNorm<Eigen::Infinity>(), 1e-12 * all.lpNorm<Eigen::Infinity>());
}

TEST(RodModel, RejectsBadInput) {
  RodNetworkInput in;
  EXPECT_THROW(RodModel::build(in), InputError);
  in.curves.push_back(straightLine({0, 0, 0}, {10, 0, 0}, 5));
  in.rodRadius = -1;
  EXPECT_THROW(RodModel::build(in), InputError);
  in.rodRadius = 0.5;
  in.junctions.push_back({{{0, 11.0}}});
  EXPECT_THROW(RodModel::build(in), InputError);
  in.junctions = {{{{3, 1.0}}}};
  EXPECT_THROW(RodModel::build(in), InputError);
  in.junctions.clear();
  in.curves[0].points[2] = in.curves[0].points[1];
  EXPECT_THROW(RodModel::build(in), InputError);
}
