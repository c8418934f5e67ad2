#include "core/solver/supernodal_cholesky.h"

#include <Eigen/Cholesky>
#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace cw::core {
namespace {

using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

}  // namespace

void SupernodalCholesky::analyze(const Eigen::SparseMatrix<double>& lower) {
  n_ = static_cast<int>(lower.rows());
  const int n = n_;
  // 1. Fill-reducing ordering: AMD on the full symmetric pattern (Eigen gives the inverse).
  std::vector<int> p0(n);
  {
    // Eigen's AMD orders the pattern of A + A^T, which the lower triangle alone gives.
    Eigen::AMDOrdering<int> amd;
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
    amd(lower, inverse);
    const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p = inverse.inverse();
    for (int i = 0; i < n; ++i) p0[i] = p.indices()[i];
  }
  // Entries (row > col after permuting), by row: what the elimination tree needs.
  struct Entry {
    int row, col, source;
  };
  std::vector<Entry> entries;
  entries.reserve(lower.nonZeros());
  for (int c = 0; c < n; ++c)
    for (int k = lower.outerIndexPtr()[c]; k < lower.outerIndexPtr()[c + 1]; ++k) {
      const int a = p0[lower.innerIndexPtr()[k]], b = p0[c];
      entries.push_back({std::max(a, b), std::min(a, b), k});
    }
  std::vector<int> rowStartA(n + 1, 0);
  for (const Entry& e : entries) ++rowStartA[e.row + 1];
  std::partial_sum(rowStartA.begin(), rowStartA.end(), rowStartA.begin());
  std::vector<int> rowCols(entries.size());
  {
    std::vector<int> next(rowStartA.begin(), rowStartA.end() - 1);
    for (const Entry& e : entries) rowCols[next[e.row]++] = e.col;
  }
  // 2. Elimination tree (Liu's algorithm with path compression).
  std::vector<int> parent(n, -1), ancestor(n, -1);
  for (int i = 0; i < n; ++i)
    for (int k = rowStartA[i]; k < rowStartA[i + 1]; ++k) {
      int j = rowCols[k];
      if (j == i) continue;
      while (ancestor[j] != -1 && ancestor[j] != i) {
        const int next = ancestor[j];
        ancestor[j] = i;
        j = next;
      }
      if (ancestor[j] == -1) {
        ancestor[j] = i;
        parent[j] = i;
      }
    }
  // 3. Postorder, so that every supernode is a run of consecutive columns.
  std::vector<int> childHead(n, -1), sibling(n, -1), post;
  post.reserve(n);
  for (int j = n - 1; j >= 0; --j)
    if (parent[j] >= 0) sibling[j] = childHead[parent[j]], childHead[parent[j]] = j;
  std::vector<int> stack;
  for (int root = 0; root < n; ++root) {
    if (parent[root] != -1) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const int j = stack.back();
      if (childHead[j] >= 0) {
        const int c = childHead[j];
        childHead[j] = sibling[c];
        stack.push_back(c);
      } else {
        post.push_back(j);
        stack.pop_back();
      }
    }
  }
  std::vector<int> q(n);
  for (int i = 0; i < n; ++i) q[post[i]] = i;
  perm_.resize(n);
  for (int i = 0; i < n; ++i) perm_[i] = q[p0[i]];
  std::vector<int> par(n, -1);
  for (int j = 0; j < n; ++j)
    if (parent[j] >= 0) par[q[j]] = q[parent[j]];
  // 4. A in the final order, by column with sorted rows (two counting sorts: by row, then
  // stably by column), and by row for step 5.
  const int nnz = static_cast<int>(entries.size());
  for (Entry& e : entries) {
    const int r = q[e.row], c = q[e.col];
    e.row = std::max(r, c);
    e.col = std::min(r, c);
  }
  std::vector<int> byRow(nnz), rowStart(n + 1, 0);
  for (const Entry& e : entries) ++rowStart[e.row + 1];
  std::partial_sum(rowStart.begin(), rowStart.end(), rowStart.begin());
  {
    std::vector<int> next(rowStart.begin(), rowStart.end() - 1);
    for (int k = 0; k < nnz; ++k) byRow[next[entries[k].row]++] = k;
  }
  aStart_.assign(n + 1, 0);
  for (const Entry& e : entries) ++aStart_[e.col + 1];
  std::partial_sum(aStart_.begin(), aStart_.end(), aStart_.begin());
  aRow_.resize(nnz);
  aSource_.resize(nnz);
  {
    std::vector<int> next(aStart_.begin(), aStart_.end() - 1);
    for (int k : byRow) {
      const int slot = next[entries[k].col]++;
      aRow_[slot] = entries[k].row;
      aSource_[slot] = entries[k].source;
    }
  }
  // 5. Row i of L is the set of columns reached from A's row i up the elimination tree. First
  // pass: column counts; then supernodes; second pass: each supernode's rows, which come out
  // sorted because rows are visited in order.
  std::vector<int> mark(n, -1), colCount(n, 0), childCount(n, 0);
  for (int j = 0; j < n; ++j)
    if (par[j] >= 0) ++childCount[par[j]];
  auto reach = [&](int i, auto&& visit) {
    mark[i] = i;
    for (int k = rowStart[i]; k < rowStart[i + 1]; ++k)
      for (int j = entries[byRow[k]].col; mark[j] != i; j = par[j]) {
        mark[j] = i;
        visit(j);
      }
  };
  for (int i = 0; i < n; ++i) reach(i, [&](int j) { ++colCount[j]; });
  // Fundamental supernodes: j joins j - 1's when it is j - 1's only parent-child link and has
  // j - 1's structure minus itself.
  first_.clear();
  superOf_.assign(n, 0);
  for (int j = 0; j < n; ++j) {
    const bool joins = j > 0 && par[j - 1] == j && colCount[j - 1] == colCount[j] + 1 && childCount[j] == 1;
    if (!joins) first_.push_back(j);
    superOf_[j] = static_cast<int>(first_.size()) - 1;
  }
  const int S = static_cast<int>(first_.size());
  first_.push_back(n);
  // Rows of supernode s below its own columns: colCount of its last column.
  rowStart_.assign(S + 1, 0);
  valStart_.assign(S + 1, 0);
  for (int s = 0; s < S; ++s) {
    const int f = first_[s], l = first_[s + 1];
    const long m = (l - f) + colCount[l - 1];
    rowStart_[s + 1] = rowStart_[s] + static_cast<int>(m);
    valStart_[s + 1] = valStart_[s] + m * (l - f);
  }
  rows_.resize(rowStart_[S]);
  std::vector<int> fillAt(S), lastRow(S, -1);
  for (int s = 0; s < S; ++s) {
    const int f = first_[s], l = first_[s + 1];
    for (int j = f; j < l; ++j) rows_[rowStart_[s] + (j - f)] = j;
    fillAt[s] = rowStart_[s] + (l - f);
  }
  std::fill(mark.begin(), mark.end(), -1);
  for (int i = 0; i < n; ++i)
    reach(i, [&](int j) {
      const int t = superOf_[j];
      if (i >= first_[t + 1] && lastRow[t] != i) {
        lastRow[t] = i;
        rows_[fillAt[t]++] = i;
      }
    });
  L_.assign(valStart_[S], 0.0);
}

long SupernodalCholesky::factorNonZeros() const {
  long total = 0;
  for (std::size_t s = 0; s + 1 < first_.size(); ++s) {
    const long w = first_[s + 1] - first_[s], m = rowStart_[s + 1] - rowStart_[s];
    total += m * w - w * (w - 1) / 2;
  }
  return total;
}

bool SupernodalCholesky::factorize(const double* values) {
  const int S = static_cast<int>(first_.size()) - 1;
  std::fill(L_.begin(), L_.end(), 0.0);
  std::vector<int> relpos(n_, -1), head(S, -1), link(S, -1), pos(S, 0);
  Eigen::MatrixXd C;
  for (int s = 0; s < S; ++s) {
    const int f = first_[s], l = first_[s + 1], w = l - f;
    const int* rs = rows_.data() + rowStart_[s];
    const int m = rowStart_[s + 1] - rowStart_[s];
    Block Ls(L_.data() + valStart_[s], m, w, Eigen::OuterStride<>(m));
    for (int i = 0; i < m; ++i) relpos[rs[i]] = i;
    for (int j = f; j < l; ++j)
      for (int k = aStart_[j]; k < aStart_[j + 1]; ++k) Ls(relpos[aRow_[k]], j - f) += values[aSource_[k]];
    // Updates from every earlier supernode with rows among this one's columns.
    for (int d = head[s]; d != -1;) {
      const int nextD = link[d];
      const int* rd = rows_.data() + rowStart_[d];
      const int md = rowStart_[d + 1] - rowStart_[d], wd = first_[d + 1] - first_[d];
      const ConstBlock Ld(L_.data() + valStart_[d], md, wd, Eigen::OuterStride<>(md));
      const int p = pos[d];
      int p2 = p;
      while (p2 < md && rd[p2] < l) ++p2;
      C.noalias() = Ld.middleRows(p, md - p) * Ld.middleRows(p, p2 - p).transpose();
      for (int jj = 0; jj < p2 - p; ++jj) {
        const int col = rd[p + jj] - f;
        for (int ii = jj; ii < md - p; ++ii) Ls(relpos[rd[p + ii]], col) -= C(ii, jj);
      }
      pos[d] = p2;
      if (p2 < md) {
        const int t = superOf_[rd[p2]];
        link[d] = head[t];
        head[t] = d;
      }
      d = nextD;
    }
    // Dense Cholesky of the diagonal block, then the rows below it.
    Block top(Ls.data(), w, w, Eigen::OuterStride<>(m));
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>>> llt(top);
    if (llt.info() != Eigen::Success || !top.diagonal().allFinite()) return false;
    for (int j = 0; j < w; ++j)
      if (!(top(j, j) > 0)) return false;
    if (m > w) {
      Block below(Ls.data() + w, m - w, w, Eigen::OuterStride<>(m));
      top.transpose().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(below);
      pos[s] = w;
      const int t = superOf_[rs[w]];
      link[s] = head[t];
      head[t] = s;
    }
    for (int i = 0; i < m; ++i) relpos[rs[i]] = -1;
  }
  return true;
}

Eigen::VectorXd SupernodalCholesky::solve(const Eigen::VectorXd& b) const {
  const int S = static_cast<int>(first_.size()) - 1;
  Eigen::VectorXd x(n_);
  for (int i = 0; i < n_; ++i) x(perm_[i]) = b(i);
  for (int s = 0; s < S; ++s) {  // L y = b
    const int f = first_[s], w = first_[s + 1] - f;
    const int* rs = rows_.data() + rowStart_[s];
    const int m = rowStart_[s + 1] - rowStart_[s];
    const ConstBlock Ls(L_.data() + valStart_[s], m, w, Eigen::OuterStride<>(m));
    auto xs = x.segment(f, w);
    Ls.topRows(w).triangularView<Eigen::Lower>().solveInPlace(xs);
    for (int i = w; i < m; ++i) x(rs[i]) -= Ls.row(i).dot(xs);
  }
  for (int s = S - 1; s >= 0; --s) {  // L^T x = y
    const int f = first_[s], w = first_[s + 1] - f;
    const int* rs = rows_.data() + rowStart_[s];
    const int m = rowStart_[s + 1] - rowStart_[s];
    const ConstBlock Ls(L_.data() + valStart_[s], m, w, Eigen::OuterStride<>(m));
    auto xs = x.segment(f, w);
    for (int i = w; i < m; ++i) xs -= Ls.row(i).transpose() * x(rs[i]);
    Ls.topRows(w).transpose().triangularView<Eigen::Upper>().solveInPlace(xs);
  }
  Eigen::VectorXd out(n_);
  for (int i = 0; i < n_; ++i) out(i) = x(perm_[i]);
  return out;
}

}  // namespace cw::core
