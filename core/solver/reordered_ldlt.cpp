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
  // The permuted lower triangle, with where each of its values comes from.
  struct Entry {
    int row, col, source;
  };
  std::vector<Entry> entries;
  entries.reserve(lower.nonZeros());
  const int* p = perm_.indices().data();
  for (int c = 0; c < lower.outerSize(); ++c)
    for (int k = lower.outerIndexPtr()[c]; k < lower.outerIndexPtr()[c + 1]; ++k) {
      const int r = lower.innerIndexPtr()[k];
      const int pr = p[r], pc = p[c];
      entries.push_back({std::max(pr, pc), std::min(pr, pc), k});
    }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.col != b.col ? a.col < b.col : a.row < b.row; });
  permuted_.resize(n, n);
  permuted_.resizeNonZeros(static_cast<Eigen::Index>(entries.size()));
  std::fill(permuted_.outerIndexPtr(), permuted_.outerIndexPtr() + n + 1, 0);
  gather_.resize(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    ++permuted_.outerIndexPtr()[entries[i].col + 1];
    permuted_.innerIndexPtr()[i] = entries[i].row;
    permuted_.valuePtr()[i] = 0.0;
    gather_[i] = entries[i].source;
  }
  std::partial_sum(permuted_.outerIndexPtr(), permuted_.outerIndexPtr() + n + 1, permuted_.outerIndexPtr());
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
