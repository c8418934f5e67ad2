#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <atomic>
#include <span>
#include <vector>

namespace cw::core {

class WorkPool;
namespace cholesky_detail {
struct NodeGraph;
struct Postorder;
}  // namespace cholesky_detail

/** Sparse Cholesky factorisation A = L L^T of a symmetric matrix given by its lower triangle,
 *  supernodal and left-looking: columns of L with the same structure are stored and updated
 *  as dense blocks, so the work runs in dense kernels instead of column by column (Eigen's
 *  SimplicialLLT/LDLT). Fill is reduced by an AMD ordering, followed by a postorder of the
 *  elimination tree so that supernodes are contiguous.
 *
 *  The analysis works on the graph of supervariables (runs of consecutive columns with the
 *  same structure: the u and v of a curve vertex), which has a quarter of the entries.
 *
 *  With a WorkPool, independent subtrees of the elimination tree are factorised in parallel
 *  (the solver's Hessian is nearly block diagonal per curve), then the rest of the tree
 *  serially. The split is fixed in analyze, so the result does not depend on the threads.
 *
 *  The factorisation fails, and says so, at the first pivot that is not positive: that is the
 *  test the network solver uses to decide that its Hessian is not positive definite.
 *
 *  Measured on pack-sphere (CPU time per Newton step): against Eigen's SimplicialLDLT with AMD
 *  the same at 37 circles, 10% less at 83 and 28% less at 304. Keeping an ordering across
 *  pattern changes was also tried (with the simplicial factorisation) and rejected: even while
 *  the pattern had grown by under 2%, the extra fill cost more than reordering saved. Tried
 *  again with this one, kept only while L grew by at most 0 to 10% per entry of A: no faster at
 *  83 circles (docs/benchmarks.md, "Both models of the surface term"). */
class SupernodalCholesky {
public:
  /** Ordering and symbolic factorisation for the pattern of `lower` (values ignored). */
  void analyze(const Eigen::SparseMatrix<double>& lower);
  /** Numeric factorisation of the matrix with the analysed pattern and these values, in the
   *  order of the lower triangle given to analyze. False at a pivot <= 0 or not finite. */
  bool factorize(const double* values, WorkPool* pool = nullptr);
  /** x with A x = b; only after a successful factorize. With a pool, the parts of the tree
   *  in parallel (the same result). */
  Eigen::VectorXd solve(const Eigen::VectorXd& b, WorkPool* pool = nullptr) const;
  /** X with A X = B for a block of right-hand sides (B n x k, each row's k values adjacent),
   *  in place, on the calling thread: each supernode is read once for all k. Supernodes that
   *  a sparse B leaves at zero are skipped. With `wanted` rows, only those rows of X are
   *  computed (the others are left unspecified), which skips most of the back-substitution. */
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  void solveInPlace(RowMajorMatrix& b, std::span<const int> wanted = {}) const;

  int size() const { return n_; }
  long factorNonZeros() const;  ///< stored entries of L (supernode blocks, lower parts)
  /** Independent parts factorised in parallel, and the share of the (estimated) work left
   *  for the serial rest; for tests and benchmarks. */
  int parallelParts() const { return static_cast<int>(partStart_.size()) - 1; }
  double serialShare() const { return serialShare_; }
  /** Big supernodes of the serial rest that both threads work on. */
  int splitSupernodes() const {
    return static_cast<int>(splitAt_.size() - std::count(splitAt_.begin(), splitAt_.end(), 0));
  }

private:
  using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  struct Scratch;
  // Factorises supernodes `list` (ascending) with scratch `w`; false at a bad pivot. `pool`
  // for the big supernodes of the serial rest.
  bool factorizeRange(const int* list, int count, const double* values, Scratch& w, bool deferOutside,
                      const std::atomic<bool>* failed, WorkPool* pool);
  bool factorizeSupernode(int s, const double* values, Scratch& w, bool deferOutside, WorkPool* pool);
  void update(int d, int p, int p2, int f, Block& Ls, const std::vector<int>& relpos,
              std::vector<double>& buffer) const;
  static bool factorDiagonal(Block& top);
  static void solveBelow(const Block& top, Block&& rows);  // rows := rows top^-T
  void linkTo(int d, int target, Scratch& w, bool deferOutside);
  // aStart_, aRow_, aSource_ for the pattern (cp, ri) in the current order.
  void mapValues(const int* cp, const int* ri);
  // analyze's last phases (the first ones are free functions of the .cpp): the supernodes and
  // their rows; then the split of the tree into parts for the threads and the serial rest.
  void symbolicFactor(const cholesky_detail::NodeGraph& g, const cholesky_detail::Postorder& o);
  void splitForThreads();
  void dealIntoParts(const std::vector<int>& candidates, const std::vector<int>& rest, const std::vector<double>& sub,
                     const std::vector<double>& cost, const std::vector<int>& count, double total);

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
  // Parallel split: part p holds supernodes order_[partStart_[p] .. partStart_[p + 1]), whole
  // subtrees; the serial rest follows up to order_.end(). partOf_[s]: s's part, -1 for the rest.
  std::vector<int> order_, partStart_, partOf_;
  std::vector<int> splitAt_;  // for big supernodes of the rest: the column where it is split, else 0
  std::vector<int> restIndex_, restColumns_;  // the rest's columns, and each column's place among them (or -1)
  double serialShare_ = 1.0;
  // Left-looking update lists: head_[s] the first supernode with rows in s's columns not yet
  // applied, link_[d] the next in the same list, pos_[d] where d's next rows start.
  std::vector<int> head_, link_, pos_;
  struct Scratch {
    std::vector<int> relpos;
    std::vector<double> update;
    std::vector<std::pair<int, int>> deferred;  // (target, d) links into the serial rest
    std::vector<std::array<int, 3>> updates;    // (d, first row, end of rows in the target's columns)
  };
  std::vector<Scratch> scratch_;
};

}  // namespace cw::core
