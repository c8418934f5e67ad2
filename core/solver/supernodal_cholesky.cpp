#include "core/solver/supernodal_cholesky.h"

#include "core/solver/work_pool.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>

namespace cw::core {
namespace {

using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

// Diagonal blocks up to this wide are factorised and solved against by hand.
constexpr int kSmall = 8;

}  // namespace

void SupernodalCholesky::linkTo(int d, int target, Scratch& w, bool deferOutside) {
  if (deferOutside && partOf_[target] < 0) {
    w.deferred.emplace_back(target, d);
  } else {
    link_[d] = head_[target];
    head_[target] = d;
  }
}

// C = rows [p, md) of Ld times rows [p, p2) transposed, scattered (lower triangle) into Ls at
// the rows relpos gives; Eigen's GEMM costs more than the arithmetic for thin Ld.
void SupernodalCholesky::update(int d, int p, int p2, int f, Block& Ls, const std::vector<int>& relpos,
                                std::vector<double>& buffer) const {
  const int* rd = rows_.data() + rowStart_[d];
  const int md = rowStart_[d + 1] - rowStart_[d], wd = first_[d + 1] - first_[d];
  const ConstBlock Ld(L_.data() + valStart_[d], md, wd, Eigen::OuterStride<>(md));
  const int rowsD = md - p, colsD = p2 - p;
  if (colsD == 0) return;
  const std::size_t need = std::size_t(rowsD) * colsD;
  if (buffer.size() < need) buffer.resize(need);
  Eigen::Map<Eigen::MatrixXd> C(buffer.data(), rowsD, colsD);
  if (wd <= 8)
    C.noalias() = Ld.middleRows(p, rowsD).lazyProduct(Ld.middleRows(p, colsD).transpose());
  else
    C.noalias() = Ld.middleRows(p, rowsD) * Ld.middleRows(p, colsD).transpose();
  for (int jj = 0; jj < colsD; ++jj) {
    const int col = rd[p + jj] - f;
    for (int ii = jj; ii < rowsD; ++ii) Ls(relpos[rd[p + ii]], col) -= C(ii, jj);
  }
}

bool SupernodalCholesky::factorizeSupernode(int s, const double* values, Scratch& sc, bool deferOutside,
                                            WorkPool* pool) {
  std::vector<int>& relpos = sc.relpos;
  const int f = first_[s], l = first_[s + 1], w = l - f;
  const int* rs = rows_.data() + rowStart_[s];
  const int m = rowStart_[s + 1] - rowStart_[s];
  Block Ls(L_.data() + valStart_[s], m, w, Eigen::OuterStride<>(m));
  Ls.setZero();
  for (int i = 0; i < m; ++i) relpos[rs[i]] = i;
  for (int j = f; j < l; ++j)
    for (int k = aStart_[j]; k < aStart_[j + 1]; ++k) Ls(relpos[aRow_[k]], j - f) += values[aSource_[k]];
  // Updates from every earlier supernode with rows among this one's columns; each moves on to
  // the supernode of its next row.
  const int split = splitAt_[s];
  sc.updates.clear();
  for (int d = head_[s]; d != -1;) {
    const int nextD = link_[d];
    const int* rd = rows_.data() + rowStart_[d];
    const int md = rowStart_[d + 1] - rowStart_[d];
    const int p = pos_[d];
    int p2 = p;
    while (p2 < md && rd[p2] < l) ++p2;
    if (split == 0) update(d, p, p2, f, Ls, relpos, sc.update);
    else sc.updates.push_back({d, p, p2});
    pos_[d] = p2;
    if (p2 < md) linkTo(d, superOf_[rd[p2]], sc, deferOutside);
    d = nextD;
  }
  Block top(Ls.data(), w, w, Eigen::OuterStride<>(m));
  if (split > 0) {
    // A big supernode of the serial rest: the updates of columns [0, split) and [split, w)
    // on two threads, and the rows below the diagonal block in two halves. The split is fixed
    // by the analysis, so one thread does the same operations.
    Scratch& other = scratch_[1];
    const int below = m - w, half = w + below / 2;
    auto halfUpdates = [&](int h) {
      for (const auto& [d, p, p2] : sc.updates) {
        const int* rd = rows_.data() + rowStart_[d];
        int pm = p;
        while (pm < p2 && rd[pm] < f + split) ++pm;
        if (h == 0) update(d, p, pm, f, Ls, relpos, sc.update);
        else update(d, pm, p2, f, Ls, relpos, other.update);
      }
    };
    if (pool) pool->run(2, halfUpdates);
    else halfUpdates(0), halfUpdates(1);
    if (!factorDiagonal(top)) return false;
    auto halfSolve = [&](int h) {
      const int r0 = h == 0 ? w : half, r1 = h == 0 ? half : m;
      if (r1 > r0) {
        solveBelow(top, Block(Ls.data() + r0, r1 - r0, w, Eigen::OuterStride<>(m)));
      }
    };
    if (pool) pool->run(2, halfSolve);
    else halfSolve(0), halfSolve(1);
  } else {
    if (!factorDiagonal(top)) return false;
    if (m > w) {
      solveBelow(top, Block(Ls.data() + w, m - w, w, Eigen::OuterStride<>(m)));
    }
  }
  for (int i = 0; i < m; ++i) relpos[rs[i]] = -1;
  if (m > w) {
    pos_[s] = w;
    linkTo(s, superOf_[rs[w]], sc, deferOutside);
  }
  return true;
}

bool SupernodalCholesky::factorDiagonal(Block& top) {
  const int w = static_cast<int>(top.cols());
  if (w <= kSmall) {
    // Most blocks are a vertex or two wide, where Eigen's LLT costs more in set-up than in
    // arithmetic: column by column, by hand.
    for (int j = 0; j < w; ++j) {
      double d = top(j, j);
      for (int k = 0; k < j; ++k) d -= top(j, k) * top(j, k);
      if (!(d > 0) || !std::isfinite(d)) return false;
      const double djj = std::sqrt(d), inv = 1.0 / djj;
      top(j, j) = djj;
      for (int i = j + 1; i < w; ++i) {
        double v = top(i, j);
        for (int k = 0; k < j; ++k) v -= top(i, k) * top(j, k);
        top(i, j) = v * inv;
      }
    }
    return true;
  }
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>>> llt(top);
  if (llt.info() != Eigen::Success || !top.diagonal().allFinite()) return false;
  for (int j = 0; j < w; ++j)
    if (!(top(j, j) > 0)) return false;
  return true;
}

void SupernodalCholesky::solveBelow(const Block& top, Block&& rows) {
  const int w = static_cast<int>(top.cols());
  if (w > kSmall) {
    top.transpose().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(rows);
    return;
  }
  // X L^T = B column by column, each an operation on a whole column (thin L: by hand, as above).
  for (int j = 0; j < w; ++j) {
    auto xj = rows.col(j);
    for (int k = 0; k < j; ++k) xj -= top(j, k) * rows.col(k);
    xj *= 1.0 / top(j, j);
  }
}

bool SupernodalCholesky::factorizeRange(const int* list, int count, const double* values, Scratch& sc,
                                        bool deferOutside, const std::atomic<bool>* failed, WorkPool* pool) {
  for (int idx = 0; idx < count; ++idx) {
    if (failed && failed->load(std::memory_order_relaxed)) return false;
    if (!factorizeSupernode(list[idx], values, sc, deferOutside, pool)) {
      for (int i = rowStart_[list[idx]]; i < rowStart_[list[idx] + 1]; ++i) sc.relpos[rows_[i]] = -1;
      return false;
    }
  }
  return true;
}

bool SupernodalCholesky::factorize(const double* values, WorkPool* pool) {
  std::fill(head_.begin(), head_.end(), -1);
  const int parts = parallelParts();
  std::atomic<bool> failed{false};
  auto part = [&](int p) {
    Scratch& sc = scratch_[p];
    sc.deferred.clear();
    if (!factorizeRange(order_.data() + partStart_[p], partStart_[p + 1] - partStart_[p], values, sc, true, &failed,
                        nullptr))
      failed.store(true, std::memory_order_relaxed);
  };
  if (pool) {
    pool->run(parts, part);
  } else {
    for (int p = 0; p < parts; ++p) part(p);
  }
  if (failed.load()) return false;
  // The serial rest: first the links from the parts into it, in part order (deterministic).
  for (int p = 0; p < parts; ++p)
    for (const auto& [target, d] : scratch_[p].deferred) link_[d] = head_[target], head_[target] = d;
  const int begin = partStart_.back();
  return factorizeRange(order_.data() + begin, static_cast<int>(order_.size()) - begin, values, scratch_[0], false,
                        nullptr, pool);
}

Eigen::VectorXd SupernodalCholesky::solve(const Eigen::VectorXd& b, WorkPool* pool) const {
  Eigen::VectorXd x(n_);
  for (int i = 0; i < n_; ++i) x(perm_[i]) = b(i);
  const int parts = parallelParts(), rest = static_cast<int>(restColumns_.size());
  auto parallel = [&](const auto& task) {
    if (pool) pool->run(parts, task);
    else for (int p = 0; p < parts; ++p) task(p);
  };
  // L y = b: the parts in parallel, each keeping what it subtracts from rows of the serial
  // rest apart (other parts' supernodes add to the same rows); then those, in part order;
  // then the rest.
  std::vector<double> toRest(std::size_t(parts) * rest, 0.0);
  auto forward = [&](int s, double* restAcc) {
    const int f = first_[s], w = first_[s + 1] - f;
    const int* rs = rows_.data() + rowStart_[s];
    const int m = rowStart_[s + 1] - rowStart_[s];
    const ConstBlock Ls(L_.data() + valStart_[s], m, w, Eigen::OuterStride<>(m));
    auto xs = x.segment(f, w);
    Ls.topRows(w).triangularView<Eigen::Lower>().solveInPlace(xs);
    for (int i = w; i < m; ++i) {
      const double v = Ls.row(i).dot(xs);
      if (restAcc && restIndex_[rs[i]] >= 0) restAcc[restIndex_[rs[i]]] += v;
      else x(rs[i]) -= v;
    }
  };
  parallel([&](int p) {
    for (int k = partStart_[p]; k < partStart_[p + 1]; ++k) forward(order_[k], toRest.data() + std::size_t(p) * rest);
  });
  for (int p = 0; p < parts; ++p)
    for (int r = 0; r < rest; ++r) x(restColumns_[r]) -= toRest[std::size_t(p) * rest + r];
  for (std::size_t k = partStart_.back(); k < order_.size(); ++k) forward(order_[k], nullptr);
  // L^T x = y, from the top: the rest, then the parts in parallel (each reads only rows that
  // are final: its own and the rest's).
  auto backward = [&](int s) {
    const int f = first_[s], w = first_[s + 1] - f;
    const int* rs = rows_.data() + rowStart_[s];
    const int m = rowStart_[s + 1] - rowStart_[s];
    const ConstBlock Ls(L_.data() + valStart_[s], m, w, Eigen::OuterStride<>(m));
    auto xs = x.segment(f, w);
    for (int i = w; i < m; ++i) xs -= Ls.row(i).transpose() * x(rs[i]);
    Ls.topRows(w).transpose().triangularView<Eigen::Upper>().solveInPlace(xs);
  };
  for (int k = static_cast<int>(order_.size()) - 1; k >= partStart_.back(); --k) backward(order_[k]);
  parallel([&](int p) {
    for (int k = partStart_[p + 1] - 1; k >= partStart_[p]; --k) backward(order_[k]);
  });
  Eigen::VectorXd out(n_);
  for (int i = 0; i < n_; ++i) out(i) = x(perm_[i]);
  return out;
}

}  // namespace cw::core
