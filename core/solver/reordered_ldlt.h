#pragma once
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <vector>

namespace cw::core {

/** Sparse LDLT of a symmetric matrix given by its lower triangle. Eigen's SimplicialLDLT<AMD>
 *  permutes the whole matrix at every factorisation; here the AMD ordering and the permuted
 *  pattern (counting-sorted) are made once per pattern and each factorisation only gathers the
 *  values into it. Keeping an ordering across pattern changes was measured and rejected: even
 *  while the pattern had grown by under 2%, the extra fill cost more (pack-sphere with 37
 *  circles: 3.2 s of CPU against 2.3 s) than the reordering saved. */
class ReorderedLdlt {
public:
  /** A new pattern: fill-reducing ordering (AMD) and symbolic factorisation. */
  void analyze(const Eigen::SparseMatrix<double>& lower);
  /** Factorises the matrix with the analysed pattern and these values (in the order of the
   *  lower triangle given to analyze). False if the factorisation broke down. */
  bool factorize(const double* values);
  /** True when every pivot of D is positive and finite: the matrix is positive definite. */
  bool positiveDefinite() const;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

private:
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm_;  // new index of each old one
  Eigen::SparseMatrix<double> permuted_;                                // lower triangle of P A P^T
  std::vector<int> gather_;  // for each value of permuted_, its index in the caller's values
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt_;
};

}  // namespace cw::core
