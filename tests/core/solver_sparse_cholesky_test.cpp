// The supernodal Cholesky against Eigen's simplicial LDLT on sparse symmetric matrices shaped
// like the solver's (rings of 2 x 2 blocks coupled at random), positive definite or not.
#include "core/solver/supernodal_cholesky.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>
#include <random>

using cw::core::SupernodalCholesky;

namespace {

// Lower triangle of B^T B + shift I for a sparse B with ring and random couplings: symmetric
// positive definite for shift > 0, indefinite for a negative shift below the smallest eigenvalue.
Eigen::SparseMatrix<double> ringMatrix(int rings, int ringSize, int couplings, double shift, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> any(0, rings * ringSize - 1);
  const int n = 2 * rings * ringSize;
  std::vector<Eigen::Triplet<double>> t;
  int row = 0;
  auto link = [&](int a, int b) {  // a row of B touching the DOFs of vertices a and b
    for (int k = 0; k < 2; ++k) {
      t.emplace_back(row, 2 * a + k, u(rng));
      t.emplace_back(row, 2 * b + k, u(rng));
    }
    ++row;
  };
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < ringSize; ++i) {
      link(r * ringSize + i, r * ringSize + (i + 1) % ringSize);
      link(r * ringSize + i, r * ringSize + (i + 2) % ringSize);
    }
  for (int c = 0; c < couplings; ++c) link(any(rng), any(rng));
  Eigen::SparseMatrix<double> B(row, n);
  B.setFromTriplets(t.begin(), t.end());
  Eigen::SparseMatrix<double> I(n, n);
  I.setIdentity();
  Eigen::SparseMatrix<double> A = Eigen::SparseMatrix<double>(B.transpose() * B) + shift * I;
  Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  return lower;
}

}  // namespace

TEST(SupernodalCholesky, SolvesLikeEigensLdlt) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Eigen::SparseMatrix<double> lower = ringMatrix(12, 39, 200 * seed, 0.1, seed);
    SupernodalCholesky chol;
    chol.analyze(lower);
    ASSERT_TRUE(chol.factorize(lower.valuePtr()));
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ref(lower);
    ASSERT_EQ(ref.info(), Eigen::Success);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd b(lower.rows());
    for (int i = 0; i < b.size(); ++i) b(i) = u(rng);
    const Eigen::VectorXd x = chol.solve(b), xr = ref.solve(b);
    const Eigen::SparseMatrix<double> A = lower.selfadjointView<Eigen::Lower>();
    EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm()) << "seed " << seed;
    EXPECT_LT((x - xr).norm(), 1e-8 * xr.norm()) << "seed " << seed;
    // The same pattern again with other values, as the solver does.
    Eigen::SparseMatrix<double> scaled = lower;
    for (int k = 0; k < scaled.nonZeros(); ++k) scaled.valuePtr()[k] *= 2.0;
    ASSERT_TRUE(chol.factorize(scaled.valuePtr()));
    EXPECT_LT((chol.solve(b) - 0.5 * x).norm(), 1e-9 * x.norm());
  }
}

TEST(SupernodalCholesky, RefusesMatricesThatAreNotPositiveDefinite) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Eigen::SparseMatrix<double> spd = ringMatrix(8, 39, 300, 0.0, seed);
    // Shift by minus a bit more than the smallest eigenvalue: indefinite, by a margin.
    Eigen::MatrixXd dense = Eigen::MatrixXd(Eigen::SparseMatrix<double>(spd.selfadjointView<Eigen::Lower>()));
    const double lowest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues()(0);
    const Eigen::SparseMatrix<double> indefinite = ringMatrix(8, 39, 300, -lowest - 0.05, seed);
    const Eigen::SparseMatrix<double> definite = ringMatrix(8, 39, 300, -lowest + 0.05, seed);
    SupernodalCholesky chol;
    chol.analyze(indefinite);
    EXPECT_FALSE(chol.factorize(indefinite.valuePtr()));
    EXPECT_TRUE(chol.factorize(definite.valuePtr()));
  }
}
