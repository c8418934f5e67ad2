#include "core/solver/reordered_ldlt.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <numeric>

namespace cw::core {

void ReorderedLdlt::analyze(const Eigen::SparseMatrix<double>& lower) {
  const int n = static_cast<int>(lower.rows());
  {
    // AMD on the full symmetric pattern; Eigen's ordering gives the inverse permutation.
    const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
    Eigen::AMDOrdering<int> amd;
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
    amd(full, inverse);
    perm_ = inverse.inverse();
  }
  // The permuted lower triangle by counting sort: columns counted, then filled column by
  // column of the input so that rows come out sorted within each permuted column after one
  // pass over the entries sorted by (permuted) row.
  const int* p = perm_.indices().data();
  const long nnz = lower.nonZeros();
  std::vector<int> rowOf(nnz), colOf(nnz);
  std::vector<int> rowCount(n + 1, 0);
  for (int c = 0; c < n; ++c)
    for (int k = lower.outerIndexPtr()[c]; k < lower.outerIndexPtr()[c + 1]; ++k) {
      const int pr = p[lower.innerIndexPtr()[k]], pc = p[c];
      rowOf[k] = std::max(pr, pc);
      colOf[k] = std::min(pr, pc);
      ++rowCount[rowOf[k] + 1];
    }
  // Bucket by row, then stable-bucket by column: entries end sorted by (column, row).
  std::partial_sum(rowCount.begin(), rowCount.end(), rowCount.begin());
  std::vector<int> byRow(nnz);
  for (long k = 0; k < nnz; ++k) byRow[rowCount[rowOf[k]]++] = int(k);
  permuted_.resize(n, n);
  permuted_.resizeNonZeros(nnz);
  int* outer = permuted_.outerIndexPtr();
  std::fill(outer, outer + n + 1, 0);
  for (long k = 0; k < nnz; ++k) ++outer[colOf[k] + 1];
  std::partial_sum(outer, outer + n + 1, outer);
  std::vector<int> next(outer, outer + n);
  gather_.resize(nnz);
  for (int k : byRow) {
    const int slot = next[colOf[k]]++;
    permuted_.innerIndexPtr()[slot] = rowOf[k];
    permuted_.valuePtr()[slot] = 0.0;
    gather_[slot] = k;
  }
  ldlt_.analyzePattern(permuted_);
}

bool ReorderedLdlt::factorize(const double* values) {
  double* v = permuted_.valuePtr();
  for (std::size_t i = 0; i < gather_.size(); ++i) v[i] = values[gather_[i]];
  ldlt_.factorize(permuted_);
  return ldlt_.info() == Eigen::Success;
}

bool ReorderedLdlt::positiveDefinite() const {
  const Eigen::VectorXd& d = ldlt_.vectorD();
  return d.allFinite() && (d.size() == 0 || d.minCoeff() > 0);
}

Eigen::VectorXd ReorderedLdlt::solve(const Eigen::VectorXd& b) const {
  // A = P^T (P A P^T) P: solve in the permuted unknowns.
  const Eigen::VectorXd pb = perm_ * b;
  const Eigen::VectorXd px = ldlt_.solve(pb);
  return perm_.transpose() * px;
}

}  // namespace cw::core
