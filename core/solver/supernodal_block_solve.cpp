// Solves with many right-hand sides at once: each supernode's dense block is read once for the
// whole block of them (matrix products instead of matrix-vector ones), which is what makes the
// heat method's thousands of back-substitutions cheap.
#include "core/solver/supernodal_cholesky.h"

#include <stdexcept>

namespace cw::core {
namespace {
using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
}  // namespace

void SupernodalCholesky::solveInPlace(RowMajorMatrix& b, std::span<const int> wanted) const {
  const Eigen::Index k = b.cols();
  RowMajorMatrix x(n_, k), below;
  for (int i = 0; i < n_; ++i) x.row(perm_[i]) = b.row(i);
  const int supernodes = static_cast<int>(first_.size()) - 1;
  // L y = b, children before parents (the supernodes are numbered in postorder). A supernode
  // whose rows are still all zero adds nothing: a sparse b (a few unit sources) touches only
  // the paths from its rows to the root.
  for (int s = 0; s < supernodes; ++s) {
    const int f = first_[s], w = first_[s + 1] - f;
    auto xs = x.middleRows(f, w);
    if ((xs.array() == 0.0).all()) continue;
    const int* rs = rows_.data() + rowStart_[s];
    const int m = rowStart_[s + 1] - rowStart_[s];
    const ConstBlock Ls(L_.data() + valStart_[s], m, w, Eigen::OuterStride<>(m));
    Ls.topRows(w).triangularView<Eigen::Lower>().solveInPlace(xs);
    if (m == w) continue;
    below.noalias() = Ls.bottomRows(m - w) * xs;
    for (int i = w; i < m; ++i) x.row(rs[i]) -= below.row(i - w);
  }
  // L^T x = y, parents before children; only the supernodes a wanted row depends on (its own
  // and its ancestors').
  std::vector<char> needed(static_cast<std::size_t>(supernodes), wanted.empty() ? 1 : 0);
  for (int row : wanted) {
    if (row < 0 || row >= n_) throw std::out_of_range("SupernodalCholesky::solveInPlace: wanted row out of range");
    for (int s = superOf_[perm_[row]]; s >= 0 && !needed[s];) {
      needed[s] = 1;
      const int w = first_[s + 1] - first_[s], m = rowStart_[s + 1] - rowStart_[s];
      s = m > w ? superOf_[rows_[rowStart_[s] + w]] : -1;  // the parent: the first row below
    }
  }
  for (int s = supernodes - 1; s >= 0; --s) {
    if (!needed[s]) continue;
    const int f = first_[s], w = first_[s + 1] - f;
    const int* rs = rows_.data() + rowStart_[s];
    const int m = rowStart_[s + 1] - rowStart_[s];
    const ConstBlock Ls(L_.data() + valStart_[s], m, w, Eigen::OuterStride<>(m));
    auto xs = x.middleRows(f, w);
    if (m > w) {
      below.resize(m - w, k);
      for (int i = w; i < m; ++i) below.row(i - w) = x.row(rs[i]);
      xs.noalias() -= Ls.bottomRows(m - w).transpose() * below;
    }
    Ls.topRows(w).transpose().triangularView<Eigen::Upper>().solveInPlace(xs);
  }
  for (int i = 0; i < n_; ++i) b.row(i) = x.row(perm_[i]);
}

}  // namespace cw::core
