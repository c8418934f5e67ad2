#include "core/analysis/modal_analysis.h"
#include "core/analysis/rod_energy.h"
#include "core/util/input_error.h"
#include "tests/core/analysis_networks.h"

#include <gtest/gtest.h>

using namespace cw::core;
using namespace cw::test;

// Analytic references. Both solve K u = lambda M u with a lumped mass, so lambda = omega^2 and
// the references are the continuum omega^2 of Euler-Bernoulli rods (no rotary inertia, which the
// lumped mass leaves out too).
//  * Free-free beam: omega^2 = (beta L)^4 EI / (rho A L^4), cos(bL) cosh(bL) = 1, so bL = 4.7300408,
//    7.8532046, 10.9956078, ... Each is double for a round rod (two bending planes).
//  * Free ring of radius R (inextensible, thin): in-plane bending mode n (n >= 2)
//    omega^2 = EI / (rho A R^4) n^2 (n^2 - 1)^2 / (n^2 + 1); out of plane, bending coupled with
//    torsion, omega^2 = EI / (rho A R^4) n^2 (n^2 - 1)^2 / (n^2 + EI / GJ), and EI / GJ = 1 + nu for
//    a circular section. Each is double (the two orientations of the mode shape).

namespace {

RodModel freeRod(int segments) {
  RodNetworkInput in;
  in.rodRadius = 0.5;
  in.curves.push_back(straightLine({0, 0, 0}, {100, 0, 0}, segments + 1));
  RodModelOptions opt;
  opt.segmentLength = 100.0 / segments;
  return RodModel::build(in, opt);
}

RodModel freeRing(double radius, int segments) {
  RodNetworkInput in;
  in.rodRadius = 0.5;
  in.curves.push_back(circle({0, 0, 0}, {0, 0, 1}, radius, segments));
  RodModelOptions opt;
  opt.segmentLength = 2.0 * M_PI * radius / segments;
  return RodModel::build(in, opt);
}

double massPerLength(const RodModel& m) { return m.material().density * M_PI * m.rodRadius() * m.rodRadius(); }

/** Fraction of a mode's nodal displacement that lies in the plane z = 0. */
double inPlaneShare(const RodModel& m, const Eigen::VectorXd& mode) {
  double in = 0, all = 0;
  for (const Eigen::Vector3d& u : nodeDisplacements(m, mode)) {
    in += u.head<2>().squaredNorm();
    all += u.squaredNorm();
  }
  return in / all;
}

}  // namespace

TEST(ModalAnalysis, FreeStraightRodBendingMatchesFreeFreeBeam) {
  const RodModel m = freeRod(60);
  const auto r = computeModes(m);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->dense);
  ASSERT_EQ(r->eigenvalues.size(), 20);
  EXPECT_EQ(r->rigidModesExcluded, 6);
  EXPECT_EQ(r->mechanismCount, 0);
  const double base = m.bendingStiffness() / (massPerLength(m) * std::pow(100.0, 4));
  const double betaL[] = {4.730040745, 7.853204624, 10.99560784};
  for (int k = 0; k < 3; ++k) {
    const double expected = std::pow(betaL[k], 4) * base;
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(r->eigenvalues[2 * k + j], expected, 0.03 * expected) << "pair " << k;
  }
  // The first bending pair is far below anything else (the third pair already sits 30x higher).
  EXPECT_GT(r->eigenvalues[2], 5.0 * r->eigenvalues[1]);
}

TEST(ModalAnalysis, FreeRingBendingMatchesRingTheory) {
  const double radius = 30.0;
  const RodModel m = freeRing(radius, 120);
  const auto r = computeModes(m);
  ASSERT_TRUE(r);
  const double base = m.bendingStiffness() / (massPerLength(m) * std::pow(radius, 4));
  const double nu = m.material().poissonRatio;
  const auto inPlane = [&](int n) { return base * n * n * std::pow(n * n - 1.0, 2) / (n * n + 1.0); };
  const auto outOfPlane = [&](int n) { return base * n * n * std::pow(n * n - 1.0, 2) / (n * n + 1.0 + nu); };
  // Ascending: out-of-plane n = 2, in-plane n = 2, out-of-plane n = 3, in-plane n = 3, each twice.
  const double expected[] = {outOfPlane(2), inPlane(2), outOfPlane(3), inPlane(3)};
  const bool planar[] = {false, true, false, true};
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 2; ++j) {
      const int i = 2 * k + j;
      EXPECT_NEAR(r->eigenvalues[i], expected[k], 0.03 * expected[k]) << "mode " << i;
      // Mode shapes too: in-plane modes move in the ring's plane, out-of-plane modes across it.
      if (planar[k]) {
        EXPECT_GT(inPlaneShare(m, r->modes.col(i)), 0.999) << "mode " << i;
      } else {
        EXPECT_LT(inPlaneShare(m, r->modes.col(i)), 0.001) << "mode " << i;
      }
    }
}

TEST(ModalAnalysis, ExactlySixRigidModesAreFoundAndExcluded) {
  for (const RodModel& m : {freeRod(60), freeRing(30.0, 120)}) {
    ModalOptions project, detect;
    detect.rigidModes = RigidModeHandling::Detect;
    const auto a = computeModes(m, project), b = computeModes(m, detect);
    ASSERT_TRUE(a && b);
    EXPECT_LT(a->rigidResidual, 1e-12);
    // Detect solves for 26 modes: exactly six are at zero and they span the rigid motions.
    EXPECT_EQ(b->rigidModesExcluded, 6);
    EXPECT_EQ(b->mechanismCount, 0);
    ASSERT_EQ(b->rigidEigenvalues.size(), 6);
    EXPECT_LT(b->rigidEigenvalues.cwiseAbs().maxCoeff(), 1e-12 * b->stiffnessScale);
    EXPECT_LT(a->rigidEigenvalues.cwiseAbs().maxCoeff(), 1e-12 * a->stiffnessScale);
    // The lowest deformation mode is far from zero, and both ways agree on all 20.
    EXPECT_GT(a->eigenvalues[0], 1e-8 * a->stiffnessScale);
    ASSERT_EQ(a->eigenvalues.size(), b->eigenvalues.size());
    for (int i = 0; i < a->eigenvalues.size(); ++i) EXPECT_NEAR(a->eigenvalues[i], b->eigenvalues[i], 1e-7 * a->eigenvalues[i]);
  }
}

TEST(ModalAnalysis, ModesSolveTheGeneralisedProblemAndAreMassOrthogonal) {
  const RodModel m = RodModel::build(derivativeNetwork(), RodModelOptions{.segmentLength = 1.0, .fuseContacts = false});
  const auto r = computeModes(m);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->mechanismCount, 0);
  Eigen::SparseMatrix<double> k;
  rodEnergy(m, restState(m), {}, nullptr, &k);
  const Eigen::VectorXd mass = m.lumpedMass();
  for (int i = 0; i < r->eigenvalues.size(); ++i) {
    const Eigen::VectorXd u = r->modes.col(i);
    const Eigen::VectorXd ku = k * u;
    EXPECT_LT((ku - r->eigenvalues[i] * mass.cwiseProduct(u)).norm(), 1e-6 * ku.norm()) << "mode " << i;
    if (i > 0) {
      EXPECT_GE(r->eigenvalues[i], r->eigenvalues[i - 1]);
    }
  }
  const Eigen::MatrixXd g = r->modes.transpose() * mass.asDiagonal() * r->modes;
  const Eigen::MatrixXd off = g - Eigen::MatrixXd(g.diagonal().asDiagonal());
  EXPECT_LT(off.cwiseAbs().maxCoeff(), 1e-6 * g.diagonal().maxCoeff());
  const Eigen::MatrixXd toRigid = rigidMotions(m).transpose() * mass.asDiagonal() * r->modes;
  EXPECT_LT(toRigid.cwiseAbs().maxCoeff(), 1e-6 * std::sqrt(g.diagonal().maxCoeff()) *
                                                std::sqrt((rigidMotions(m).transpose() * mass.asDiagonal() * rigidMotions(m)).diagonal().maxCoeff()));
  // Scaled to unit mass-weighted RMS nodal displacement.
  double total = 0.0, ms = 0.0;
  const auto d = nodeDisplacements(m, r->modes.col(0));
  for (std::size_t j = 0; j < d.size(); ++j) {
    total += m.nodes()[j].mass;
    ms += m.nodes()[j].mass * d[j].squaredNorm();
  }
  EXPECT_NEAR(ms / total, 1.0, 1e-9);
}

TEST(ModalAnalysis, SparseAndDenseSolversAgree) {
  const RodModel m = freeRing(20.0, 60);
  ModalOptions sparse, dense;
  sparse.solver = EigenSolverKind::Sparse;
  dense.solver = EigenSolverKind::Dense;
  sparse.modeCount = dense.modeCount = 12;
  const auto a = computeModes(m, sparse), b = computeModes(m, dense);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(a->dense);
  EXPECT_TRUE(b->dense);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(a->eigenvalues[i], b->eigenvalues[i], 1e-8 * b->eigenvalues[i]);
}

TEST(ModalAnalysis, DetachedPiecesAreReportedNotAnalysed) {
  RodNetworkInput in;
  in.rodRadius = 0.5;
  in.curves.push_back(circle({0, 0, 0}, {0, 0, 1}, 30.0, 120));
  in.curves.push_back(circle({100, 0, 0}, {0, 0, 1}, 10.0, 40));  // far away, not joined
  const RodModel m = RodModel::build(in, RodModelOptions{.segmentLength = 1.5});
  ASSERT_EQ(m.components().size(), 2u);
  EXPECT_TRUE(m.components()[0].modelled);
  EXPECT_FALSE(m.components()[1].modelled);
  EXPECT_EQ(m.curves().size(), 1u);
  EXPECT_EQ(m.curveOfInput(1), -1);
  ModalOptions detect;
  detect.rigidModes = RigidModeHandling::Detect;
  const auto r = computeModes(m, detect);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->rigidModesExcluded, 6);  // not twelve
  EXPECT_EQ(r->mechanismCount, 0);
  // The other piece can be modelled on request.
  const RodModel other = RodModel::build(in, RodModelOptions{.segmentLength = 1.5, .component = 1});
  EXPECT_EQ(other.curves().size(), 1u);
  EXPECT_EQ(other.curves()[0].input, 1);
}

TEST(ModalAnalysis, CancellingStopsTheEigensolver) {
  const RodModel m = freeRing(30.0, 400);
  int calls = 0, afterCancel = 0;
  bool cancelled = false;
  const auto r = computeModes(m, {}, [&](double f) {
    ++calls;
    if (cancelled) ++afterCancel;
    if (f > 0.4) cancelled = true;  // inside the Lanczos iterations
    return !cancelled;
  });
  EXPECT_FALSE(r.has_value());
  EXPECT_TRUE(cancelled);
  EXPECT_EQ(afterCancel, 0);
  // A full run applies the operator many more times than the cancelled one did.
  int full = 0;
  ASSERT_TRUE(computeModes(m, {}, [&](double) { return ++full > 0; }));
  EXPECT_GT(full, 2 * calls);
}

TEST(ModalAnalysis, RejectsBadOptions) {
  const RodModel m = freeRod(20);
  ModalOptions o;
  o.modeCount = 0;
  EXPECT_THROW(computeModes(m, o), InputError);
}
