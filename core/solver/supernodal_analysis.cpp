// SupernodalCholesky's analysis: supervariables, the fill-reducing ordering, the elimination
// tree, the supernodes and their rows, and the split of the tree between the threads.
#include "core/solver/supernodal_cholesky.h"

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <numeric>
#include <queue>

namespace cw::core {
namespace {

// Parts the parallel subtrees are dealt into: more than the two threads, so that a thread
// delayed by the machine leaves less of the work to wait for.
constexpr int kParts = 4;
// Supernodes of the serial rest at least this wide and costly are worked on by both threads.
constexpr int kSplitWidth = 16;
constexpr double kSplitCost = 2e5;  // in w m^2
// The split's estimate of the rest's time relative to its work (two threads on big supernodes).
constexpr double kRestTime = 0.6;
// A supernode's estimated cost is w m^2 plus this per row: the overhead of an update.
constexpr double kUpdateOverhead = 20.0;

// Counting sort of (key, value) pairs into CSR-like arrays: start has keys + 1 entries.
template <class KeyOf, class ValueOf>
void bucket(int keys, int count, KeyOf key, ValueOf value, std::vector<int>& start, std::vector<int>& out) {
  start.assign(keys + 1, 0);
  for (int k = 0; k < count; ++k) ++start[key(k) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  out.resize(count);
  std::vector<int> next(start.begin(), start.end() - 1);
  for (int k = 0; k < count; ++k) out[next[key(k)]++] = value(k);
}

}  // namespace

namespace cholesky_detail {

/** Supervariables (runs of consecutive columns with the same structure) and their graph. */
struct NodeGraph {
  std::vector<int> nodeOf, nodeFirst;  ///< each column's node; each node's first column (+ n at the end)
  int nodes = 0;
  std::vector<int> edgeA, edgeB;       ///< edge k joins edgeA[k] < edgeB[k]
  int edges() const { return static_cast<int>(edgeA.size()); }
};

/** The nodes' elimination tree (Liu's algorithm with path compression) in its postorder, so
 *  that every supernode is a run of consecutive nodes: fin[node] its final position, par and
 *  size by final position, colFirst the first column of each. */
struct Postorder {
  std::vector<int> fin, par, size, colFirst;
};

}  // namespace cholesky_detail

namespace {

using cholesky_detail::NodeGraph;
using cholesky_detail::Postorder;

/** The lower triangle by column without duplicates: the input's own arrays when they are that
 *  already (the solver's are), otherwise sorted out here (an entry above the diagonal stands
 *  for its mirror). */
struct LowerStructure {
  std::vector<int> startCopy, rowCopy;
  const int* start = nullptr;
  const int* row = nullptr;
};

void lowerStructure(int n, const int* cp, const int* ri, LowerStructure& out) {
  const int nnz = cp[n];
  bool plain = true;
  for (int c = 0; c < n && plain; ++c)
    for (int k = cp[c]; k < cp[c + 1]; ++k)
      if (ri[k] < c || (k > cp[c] && ri[k] <= ri[k - 1])) {
        plain = false;
        break;
      }
  out.start = cp, out.row = ri;
  if (plain) return;
  std::vector<int> entryCol(nnz), entryRow(nnz), mark(n, -1);
  for (int c = 0; c < n; ++c)
    for (int k = cp[c]; k < cp[c + 1]; ++k) entryCol[k] = std::min(ri[k], c), entryRow[k] = std::max(ri[k], c);
  std::vector<int>& cs = out.startCopy;
  std::vector<int>& cr = out.rowCopy;
  bucket(n, nnz, [&](int k) { return entryCol[k]; }, [&](int k) { return entryRow[k]; }, cs, cr);
  int kept = 0;
  for (int c = 0; c < n; ++c) {
    const int b = cs[c], e = cs[c + 1];
    cs[c] = kept;
    for (int k = b; k < e; ++k)
      if (mark[cr[k]] != c) mark[cr[k]] = c, cr[kept++] = cr[k];
  }
  cs[n] = kept;
  out.start = cs.data(), out.row = cr.data();
}


NodeGraph supervariables(int n, const int* cs, const int* cr) {
  // same[j] when columns j and j + 1 of the symmetric matrix have the same structure (each in
  // the other's): in every earlier column both rows or neither, column j holding j + 1 and
  // otherwise the rows of column j + 1.
  std::vector<char> same(n, 1);
  std::vector<int> mark(n, -1);
  if (n > 0) same[n - 1] = 0;
  for (int k = 0; k < n; ++k) {
    mark[k] = k;
    for (int t = cs[k]; t < cs[k + 1]; ++t) mark[cr[t]] = k;
    for (int t = cs[k]; t < cs[k + 1]; ++t) {
      const int r = cr[t];
      if (r <= k) continue;
      if (r + 1 < n && mark[r + 1] != k) same[r] = 0;
      if (r - 1 > k && mark[r - 1] != k) same[r - 1] = 0;
    }
    if (k + 1 < n && same[k]) {
      int below = 0, belowNext = 0;
      bool ok = mark[k + 1] == k;
      for (int t = cs[k]; t < cs[k + 1]; ++t) below += cr[t] > k + 1;
      for (int t = cs[k + 1]; t < cs[k + 2]; ++t)
        if (cr[t] > k + 1) ++belowNext, ok = ok && mark[cr[t]] == k;
      if (!ok || below != belowNext) same[k] = 0;
    }
  }
  NodeGraph g;
  g.nodeOf.resize(n);
  for (int j = 0; j < n; ++j) {
    if (j == 0 || !same[j - 1]) g.nodeFirst.push_back(j);
    g.nodeOf[j] = static_cast<int>(g.nodeFirst.size()) - 1;
  }
  g.nodes = static_cast<int>(g.nodeFirst.size());
  g.nodeFirst.push_back(n);
  // The node graph, lower triangle without the diagonal, from each node's first column.
  std::fill(mark.begin(), mark.end(), -1);
  for (int a = 0; a < g.nodes; ++a) {
    const int f = g.nodeFirst[a];
    mark[a] = a;
    for (int t = cs[f]; t < cs[f + 1]; ++t) {
      const int b = g.nodeOf[cr[t]];
      if (mark[b] != a) mark[b] = a, g.edgeA.push_back(a), g.edgeB.push_back(b);
    }
  }
  return g;
}

/** Fill-reducing order of the nodes (node -> position): Eigen's AMD
 *  (internal::minimum_degree_ordering, what AMDOrdering runs) on the node graph's symmetric
 *  pattern, built here directly: AMDOrdering would form A^T + A through two sparse copies,
 *  which cost about as much as the ordering. Eigen's port of it expects the diagonal in the
 *  pattern (without, the fill grew sixfold). */
std::vector<int> minimumDegreeOrder(const NodeGraph& g) {
  const int M = g.nodes, E = g.edges();
  std::vector<int> p0(M);
  std::iota(p0.begin(), p0.end(), 0);
  if (M < 3 || E == 0) return p0;
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> G(M, M);
  G.resizeNonZeros(2 * E + M);
  int* gp = G.outerIndexPtr();
  int* gi = G.innerIndexPtr();
  std::fill(gp, gp + M + 1, 0);
  for (int a = 0; a < M; ++a) ++gp[a + 1];
  for (int k = 0; k < E; ++k) ++gp[g.edgeA[k] + 1], ++gp[g.edgeB[k] + 1];
  std::partial_sum(gp, gp + M + 1, gp);
  std::vector<int> next(gp, gp + M);
  for (int a = 0; a < M; ++a) gi[next[a]++] = a;
  for (int k = 0; k < E; ++k) gi[next[g.edgeA[k]]++] = g.edgeB[k], gi[next[g.edgeB[k]]++] = g.edgeA[k];
  std::fill(G.valuePtr(), G.valuePtr() + 2 * E + M, 0.0);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::internal::minimum_degree_ordering(G, order);
  for (int k = 0; k < M; ++k) p0[order.indices()[k]] = k;
  return p0;
}

/** The node graph's entries by row in an order: row of each, and the columns in it. */
void rowsInOrder(const NodeGraph& g, const std::vector<int>& order, std::vector<int>& rowStart,
                 std::vector<int>& rowCols) {
  bucket(g.nodes, g.edges(), [&](int k) { return std::max(order[g.edgeA[k]], order[g.edgeB[k]]); },
         [&](int k) { return std::min(order[g.edgeA[k]], order[g.edgeB[k]]); }, rowStart, rowCols);
}


Postorder eliminationPostorder(const NodeGraph& g, const std::vector<int>& p0) {
  const int M = g.nodes;
  std::vector<int> rowStart, rowCols;
  rowsInOrder(g, p0, rowStart, rowCols);
  std::vector<int> parent(M, -1), ancestor(M, -1);
  for (int i = 0; i < M; ++i)
    for (int k = rowStart[i]; k < rowStart[i + 1]; ++k) {
      int j = rowCols[k];
      while (ancestor[j] != -1 && ancestor[j] != i) {
        const int next = ancestor[j];
        ancestor[j] = i;
        j = next;
      }
      if (ancestor[j] == -1) ancestor[j] = i, parent[j] = i;
    }
  std::vector<int> childHead(M, -1), sibling(M, -1), post, stack;
  post.reserve(M);
  for (int j = M - 1; j >= 0; --j)
    if (parent[j] >= 0) sibling[j] = childHead[parent[j]], childHead[parent[j]] = j;
  for (int root = 0; root < M; ++root) {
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
  Postorder o;
  std::vector<int> q(M);
  o.fin.resize(M), o.par.assign(M, -1), o.size.resize(M), o.colFirst.assign(M + 1, 0);
  for (int i = 0; i < M; ++i) q[post[i]] = i;
  for (int a = 0; a < M; ++a) o.fin[a] = q[p0[a]], o.size[o.fin[a]] = g.nodeFirst[a + 1] - g.nodeFirst[a];
  for (int j = 0; j < M; ++j)
    if (parent[j] >= 0) o.par[q[j]] = q[parent[j]];
  for (int i = 0; i < M; ++i) o.colFirst[i + 1] = o.colFirst[i] + o.size[i];
  return o;
}

/** Columns a relaxed supernode may reach by joining its parent, whatever zeros that adds: such
 *  thin blocks cost more in per-update overhead than in arithmetic. (CHOLMOD's defaults, up to
 *  16 columns at 80% zeros and beyond at 5 to 10%, made the factor 30% bigger and no faster
 *  here; 4 columns took 4 to 7% of the instructions off for 4% more entries.) */
constexpr int kRelaxedColumns = 4;

/** First node of each supernode (+ the node count): fundamental supernodes (node j joins j - 1's
 *  when it is j - 1's only parent-child link and has j - 1's structure minus itself), then
 *  relaxed (a supernode joins the next one when that is its parent, up to kRelaxedColumns). */
std::vector<int> supernodeStarts(const Postorder& o, const std::vector<int>& below) {
  const int M = static_cast<int>(o.par.size());
  std::vector<int> childCount(M, 0), fundamental;
  for (int j = 0; j < M; ++j)
    if (o.par[j] >= 0) ++childCount[o.par[j]];
  for (int j = 0; j < M; ++j) {
    const bool joins = j > 0 && o.par[j - 1] == j && below[j - 1] == below[j] + o.size[j] && childCount[j] == 1;
    if (!joins) fundamental.push_back(j);
  }
  fundamental.push_back(M);
  std::vector<int> superFirst;
  const int F = static_cast<int>(fundamental.size()) - 1;
  int groupFirst = 0;  // first node of the current group
  for (int f = 0; f < F; ++f) {
    const int last = fundamental[f + 1] - 1;
    const bool parentNext = f + 1 < F && o.par[last] == fundamental[f + 1];
    if (parentNext && o.colFirst[fundamental[f + 2]] - o.colFirst[groupFirst] <= kRelaxedColumns) continue;
    superFirst.push_back(groupFirst);
    groupFirst = fundamental[f + 1];
  }
  superFirst.push_back(M);
  return superFirst;
}

}  // namespace

void SupernodalCholesky::analyze(const Eigen::SparseMatrix<double>& input) {
  Eigen::SparseMatrix<double> copy;
  const Eigen::SparseMatrix<double>* in = &input;
  if (!input.isCompressed()) {
    copy = input;
    copy.makeCompressed();
    in = &copy;
  }
  const int* cp = in->outerIndexPtr();
  const int* ri = in->innerIndexPtr();
  n_ = static_cast<int>(in->rows());
  LowerStructure lower;
  lowerStructure(n_, cp, ri, lower);
  const NodeGraph g = supervariables(n_, lower.start, lower.row);
  const Postorder o = eliminationPostorder(g, minimumDegreeOrder(g));
  perm_.resize(n_);
  for (int c = 0; c < n_; ++c) perm_[c] = o.colFirst[o.fin[g.nodeOf[c]]] + (c - g.nodeFirst[g.nodeOf[c]]);
  mapValues(cp, ri);
  symbolicFactor(g, o);
  splitForThreads();
}

void SupernodalCholesky::symbolicFactor(const cholesky_detail::NodeGraph& g, const cholesky_detail::Postorder& o) {
  // Row i of L (in nodes) is the set of nodes reached from the graph's row i up the elimination
  // tree. First pass: column counts in rows; then supernodes; second pass: each supernode's
  // rows, which come out sorted because rows are visited in order.
  const int M = g.nodes;
  std::vector<int> rowStart, rowCols;
  rowsInOrder(g, o.fin, rowStart, rowCols);
  std::vector<int> nodeMark(M, -1), below(M, 0);
  auto reach = [&](int i, auto&& visit) {
    nodeMark[i] = i;
    for (int k = rowStart[i]; k < rowStart[i + 1]; ++k)
      for (int j = rowCols[k]; nodeMark[j] != i; j = o.par[j]) {
        nodeMark[j] = i;
        visit(j);
      }
  };
  for (int i = 0; i < M; ++i) reach(i, [&](int j) { below[j] += o.size[i]; });
  const std::vector<int> superFirst = supernodeStarts(o, below);
  const int S = static_cast<int>(superFirst.size()) - 1;
  std::vector<int> superOfNode(M);
  for (int s = 0; s < S; ++s) std::fill(superOfNode.begin() + superFirst[s], superOfNode.begin() + superFirst[s + 1], s);
  first_.resize(S + 1);
  for (int s = 0; s <= S; ++s) first_[s] = o.colFirst[superFirst[s]];
  superOf_.resize(n_);
  for (int s = 0; s < S; ++s) std::fill(superOf_.begin() + first_[s], superOf_.begin() + first_[s + 1], s);
  // Rows of supernode s below its own columns: those below its last node.
  rowStart_.assign(S + 1, 0);
  valStart_.assign(S + 1, 0);
  for (int s = 0; s < S; ++s) {
    const long w = first_[s + 1] - first_[s];
    const long m = w + below[superFirst[s + 1] - 1];
    rowStart_[s + 1] = rowStart_[s] + static_cast<int>(m);
    valStart_[s + 1] = valStart_[s] + m * w;
  }
  rows_.resize(rowStart_[S]);
  std::vector<int> fillAt(S), lastRow(S, -1);
  for (int s = 0; s < S; ++s) {
    for (int j = first_[s]; j < first_[s + 1]; ++j) rows_[rowStart_[s] + (j - first_[s])] = j;
    fillAt[s] = rowStart_[s] + (first_[s + 1] - first_[s]);
  }
  std::fill(nodeMark.begin(), nodeMark.end(), -1);
  for (int i = 0; i < M; ++i)
    reach(i, [&](int j) {
      const int t = superOfNode[j];
      if (i >= superFirst[t + 1] && lastRow[t] != i) {
        lastRow[t] = i;
        for (int c = o.colFirst[i]; c < o.colFirst[i + 1]; ++c) rows_[fillAt[t]++] = c;
      }
    });
  L_.resize(valStart_[S]);
}

void SupernodalCholesky::splitForThreads() {
  // Supernodes are in postorder: the subtree of s is the run of supernodes ending at s. Greedily
  // move the heaviest subtree's root to the serial rest (its children become candidates) while
  // that lowers the estimated time, rest + max(heaviest candidate, half of all candidates);
  // then deal the candidates into parts, heaviest first.
  const int S = static_cast<int>(first_.size()) - 1;
  std::vector<int> sparent(S, -1), count(S, 1);
  std::vector<double> cost(S), sub(S);
  for (int s = 0; s < S; ++s) {
    const double w = first_[s + 1] - first_[s], m = rowStart_[s + 1] - rowStart_[s];
    cost[s] = w * m * m + kUpdateOverhead * m;
    if (m > w) sparent[s] = superOf_[rows_[rowStart_[s] + static_cast<int>(w)]];
  }
  std::vector<std::vector<int>> children(S);
  double total = 0;
  for (int s = 0; s < S; ++s) {
    sub[s] += cost[s];
    total += cost[s];
    if (sparent[s] >= 0) sub[sparent[s]] += sub[s], count[sparent[s]] += count[s], children[sparent[s]].push_back(s);
  }
  auto lighter = [&](int a, int b) { return sub[a] < sub[b] || (sub[a] == sub[b] && a > b); };
  std::vector<int> roots;
  for (int s = 0; s < S; ++s)
    if (sparent[s] < 0) roots.push_back(s);
  auto greedy = [&](int steps, std::vector<int>* rest) {
    std::priority_queue<int, std::vector<int>, decltype(lighter)> heap(lighter, roots);
    double restCost = 0, candidates = total, best = total;
    int bestSteps = 0;
    for (int k = 0; k < steps && !heap.empty(); ++k) {
      const int h = heap.top();
      heap.pop();
      if (rest) rest->push_back(h);
      restCost += cost[h];
      candidates -= cost[h];
      for (int c : children[h]) heap.push(c);
      const double estimate = kRestTime * restCost + std::max(heap.empty() ? 0.0 : sub[heap.top()], 0.5 * candidates);
      if (estimate < best) best = estimate, bestSteps = k + 1;
      if (kRestTime * restCost >= best) break;
    }
    std::vector<int> left;
    while (!heap.empty()) left.push_back(heap.top()), heap.pop();
    return std::pair(bestSteps, left);
  };
  std::vector<int> rest;
  const std::vector<int> candidates = greedy(greedy(S, nullptr).first, &rest).second;
  dealIntoParts(candidates, rest, sub, cost, count, total);
}

void SupernodalCholesky::dealIntoParts(const std::vector<int>& candidates, const std::vector<int>& rest,
                                       const std::vector<double>& sub, const std::vector<double>& cost,
                                       const std::vector<int>& count, double total) {
  const int S = static_cast<int>(first_.size()) - 1;
  order_.clear();
  partStart_.assign(1, 0);
  partOf_.assign(S, -1);
  serialShare_ = 1.0;
  if (candidates.size() >= 2 && total > 0) {
    // candidates come heaviest first: deal each to the lightest part.
    const int parts = std::min<int>(kParts, static_cast<int>(candidates.size()));
    std::vector<double> load(parts, 0.0);
    std::vector<std::vector<int>> members(parts);
    for (int c : candidates) {
      const int p = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
      load[p] += sub[c];
      members[p].push_back(c);
    }
    for (int p = 0; p < parts; ++p) {
      std::sort(members[p].begin(), members[p].end());
      for (int root : members[p])
        for (int s = root - count[root] + 1; s <= root; ++s) order_.push_back(s), partOf_[s] = p;
      partStart_.push_back(static_cast<int>(order_.size()));
    }
    double restCost = 0;
    for (int s : rest) restCost += cost[s];
    serialShare_ = restCost / total;
  }
  for (int s = 0; s < S; ++s)
    if (partOf_[s] < 0) order_.push_back(s);
  restIndex_.assign(n_, -1);
  restColumns_.clear();
  for (std::size_t k = partStart_.back(); k < order_.size(); ++k)
    for (int c = first_[order_[k]]; c < first_[order_[k] + 1]; ++c)
      restIndex_[c] = static_cast<int>(restColumns_.size()), restColumns_.push_back(c);
  // Big supernodes of the serial rest are split in two (see factorizeSupernode): the columns
  // where the work of the updates (column j's rows below j) is halved.
  splitAt_.assign(S, 0);
  for (int s = 0; s < S; ++s) {
    const int w = first_[s + 1] - first_[s], m = rowStart_[s + 1] - rowStart_[s];
    if (partOf_[s] >= 0 || w < kSplitWidth || cost[s] < kSplitCost) continue;
    const double all = double(w) * m - 0.5 * double(w) * w;
    double acc = 0;
    int j = 0;
    while (j < w && acc + (m - j) <= 0.5 * all) acc += m - j, ++j;
    splitAt_[s] = std::clamp(j, 1, w - 1);
  }
  head_.assign(S, -1);
  link_.assign(S, -1);
  pos_.assign(S, 0);
  scratch_.resize(std::max(2, parallelParts()));
  for (Scratch& w : scratch_) w.relpos.assign(n_, -1);
}

void SupernodalCholesky::mapValues(const int* cp, const int* ri) {
  // A in the final order, by column, and where each value comes from.
  const int nnz = cp[n_];
  std::vector<int> row(nnz), col(nnz);
  for (int c = 0; c < n_; ++c)
    for (int k = cp[c]; k < cp[c + 1]; ++k) {
      row[k] = std::max(perm_[ri[k]], perm_[c]);
      col[k] = std::min(perm_[ri[k]], perm_[c]);
    }
  bucket(n_, nnz, [&](int k) { return col[k]; }, [](int k) { return k; }, aStart_, aSource_);
  aRow_.resize(nnz);
  for (int t = 0; t < nnz; ++t) aRow_[t] = row[aSource_[t]];
}

long SupernodalCholesky::factorNonZeros() const {
  long total = 0;
  for (std::size_t s = 0; s + 1 < first_.size(); ++s) {
    const long w = first_[s + 1] - first_[s], m = rowStart_[s + 1] - rowStart_[s];
    total += m * w - w * (w - 1) / 2;
  }
  return total;
}

}  // namespace cw::core
