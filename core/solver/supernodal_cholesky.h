#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace cw::core {

/** Sparse Cholesky factorisation A = L L^T of a symmetric matrix given by its lower triangle,
 *  supernodal and left-looking: columns of L with the same structure are stored and updated
 *  as dense blocks, so the work runs in dense kernels instead of column by column (Eigen's
 *  SimplicialLLT/LDLT). Fill is reduced by an AMD ordering, followed by a postorder of the
 *  elimination tree so that supernodes are contiguous.
 *
 *  The factorisation fails, and says so, at the first pivot that is not positive: that is the
 *  test the network solver uses to decide that its Hessian is not positive definite.
 *
 *  Measured on pack-sphere (CPU time per Newton step): against Eigen's SimplicialLDLT with AMD
 *  the same at 37 circles, 10% less at 83 and 28% less at 304. Keeping an ordering across
 *  pattern changes was also tried (with the simplicial factorisation) and rejected: even while
 *  the pattern had grown by under 2%, the extra fill cost more than reordering saved. */
class SupernodalCholesky {
public:
  /** Ordering and symbolic factorisation for the pattern of `lower` (values ignored). */
  void analyze(const Eigen::SparseMatrix<double>& lower);
  /** Numeric factorisation of the matrix with the analysed pattern and these values, in the
   *  order of the lower triangle given to analyze. False at a pivot <= 0 or not finite. */
  bool factorize(const double* values);
  /** x with A x = b; only after a successful factorize. */
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;

  int size() const { return n_; }
  long factorNonZeros() const;  ///< stored entries of L (supernode blocks, lower parts)

private:
  int n_ = 0;
  std::vector<int> perm_;       // perm_[old] = new
  // A in the new order, lower triangle by column, and where each value comes from.
  std::vector<int> aStart_, aRow_, aSource_;
  // Supernodes: columns [first_[s], first_[s + 1]); rows rows_[rowStart_[s] ..) (the
  // supernode's own columns first); values in a dense column-major block at valStart_[s].
  std::vector<int> first_, rowStart_, rows_;
  std::vector<long> valStart_;
  std::vector<int> superOf_;    // supernode of each column
  std::vector<double> L_;
};

}  // namespace cw::core
