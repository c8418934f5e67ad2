#pragma once
#include "core/solver/embedding_surface.h"
#include "core/solver/energies/energies.h"

#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

namespace cw::core {

/** What a local energy variable refers to: a vertex's 3D position, its surface normal, or a
 *  scalar (a curve scale s or a curve parameter t). */
enum class SlotKind : std::uint8_t { Position, Normal, Scalar };
struct Slot {
  SlotKind kind;
  int id;  ///< global vertex index, or scalar index
};

/** The degrees of freedom: two parametric ones (u, v) per free vertex, one per free scalar. */
struct DofLayout {
  std::vector<int> vertexDof;  ///< first of the vertex's two DOFs, or -1 when it is fixed
  std::vector<int> scalarDof;  ///< the scalar's DOF, or -1
  int dofCount = 0;
  bool isFree(const Slot& s) const {
    return s.kind == SlotKind::Scalar ? scalarDof[s.id] >= 0 : vertexDof[s.id] >= 0;
  }
};

/** Which Hessian the assembler builds. Exact: the full chain rule below. SpringsGaussNewton:
 *  the same, except that the spring terms (contact springs and pulls) are Gauss-Newton: they
 *  leave out their surface second-derivative term (dE/dx_c) d2x_c/dp2, and the contact spring
 *  its own second derivatives in the sliding parameters. Those terms are proportional to the
 *  spring force,
 *  so with mu_c = 1e7 and two far-apart connection points it makes the Hessian strongly
 *  indefinite; the regulariser that then has to be added penalises moving whole curves and
 *  Newton drags single vertices out into spikes instead. Without it the spring's Hessian is
 *  J^T H J, positive semidefinite, and once the spring is closed the term vanishes anyway, so
 *  the convergence near a solution is unchanged. */
enum class HessianModel : std::uint8_t {
  Exact,
  SpringsGaussNewton,
  /** SpringsGaussNewton, and the other energies' surface term gathered per vertex,
   *  (sum of dE/dx) . d2x/dp2, and projected onto its positive semidefinite part. Where the
   *  surface bends away from the gradient (saddles and hollows, wherever stretched curves pull
   *  across a concave fold) that term is negative, and with the exact term the solver has to
   *  add the regulariser mu_reg^n J^T J, n = 3 to 5, on nearly every step: on the bunny the
   *  circles of a packing then grow about half as fast as on a sphere. Projected, the Hessian
   *  needs no regulariser there (the same packing reaches in 150 steps the coverage the exact
   *  term reached in 900). Near a solution the term is small against the elastic Hessian,
   *  so convergence is barely changed. */
  ProjectedSurface,
};

/** Whether the model leaves out the springs' surface and sliding second-derivative terms. */
inline bool springsGaussNewton(HessianModel m) { return m != HessianModel::Exact; }

/** Gathers gradient and Hessian of a sum of local energies in the parametric DOFs, applying the
 *  chain rule of section 3.5 once for every energy:
 *    dE/dp = J^T dE/dx + N^T dE/dn,
 *    d2E/dp2 = [J N]^T H [J N] + sum_c (dE/dx_c) d2x_c/dp2.
 *  The one term left out is sum_c (dE/dn_c) d2n_c/dp2 of the bending energy: it needs third
 *  derivatives of the surface, which the limit surface evaluator does not provide. It is
 *  proportional to the bending residual (kappa . n - restKappa) and vanishes at rest.
 *
 *  The Hessian is kept as the lower triangle of a compressed sparse matrix whose pattern is
 *  reused between assemblies; entries outside it are collected and merged in finish(), which
 *  then reports that the pattern changed (so the caller re-analyses its factorisation). */
class HessianAssembler {
public:
  /** Starts an assembly: zero gradient and values. */
  void begin(const DofLayout& layout, const std::vector<VertexFrame>& frames, HessianModel model = HessianModel::Exact);

  /** Lanes let several threads add terms at once: each lane has its own list of entries outside
   *  the pattern and its own fixed-block record, and terms added concurrently on different
   *  lanes must touch disjoint DOFs (no row or column in common). Lane 0 always exists; more
   *  are kept (with their records) until the count changes. */
  void setLanes(int count);
  int lanes() const { return static_cast<int>(lanes_.size()); }

  /** Adds a local energy with `slotCount` slots whose variables (3 per Position or Normal slot,
   *  1 per Scalar) are in slot order; g has n entries and H is n x n, column-major. `spring`
   *  marks a spring term, whose surface second-derivative term the HessianModel may leave out. */
  void addLocal(const Slot* slotList, int slotCount, const double* g, const double* H, int n, bool spring = false,
                int lane = 0);
  template <int N>
  void add(const Slot* slotList, int slotCount, const energy::Derivatives<N>& d, bool spring = false, int lane = 0) {
    addLocal(slotList, slotCount, d.gradient.data(), d.hessian.data(), N, spring, lane);
  }
  /** A term's gradient (g in the slots' variables, as for add) without its Hessian; on lane 0. */
  void addGradientOnly(const Slot* slotList, int slotCount, const double* g);
  /** The bending term's shape, given in its own variables y = (e0, e1, n) with
   *  e0 = x_m - x_a, e1 = x_b - x_m and n the normal at m (energy::bendingInEdges): the chain
   *  rule to (p_a, p_m, p_b) in one pass, written out by hand because this term is a third of
   *  an assembly and the general addLocal would first expand it to 12 variables. */
  void addBending(int a, int m, int b, const energy::Derivatives<9>& d, int lane = 0);
  /** The stretching term of edge (a, b) with scale scalar `scale`, from the derivatives in r
   *  and s (energy::stretchingParts): J^T Hxx J = (frr - fr / r) (J^T u)(J^T u)^T
   *  + (fr / r) J^T J per block, by hand for the same reason. */
  void addStretching(int a, int b, int scale, const energy::StretchingParts& d, int lane = 0);
  /** Adds v to the lower-triangle entry (row, col), row >= col. */
  void addEntry(int row, int col, double v, int lane = 0);
  /** Adds the 2 x 2 block R at rows (r, r + 1), columns (c, c + 1), r > c + 1 or r == c (then
   *  only its lower triangle). A vertex's two DOFs are adjacent rows of a column. */
  void addBlock(int r, int c, const Eigen::Matrix2d& R, int lane = 0);
  /** Brackets terms that come in the same order at every assembly (each curve's own energies):
   *  their scatter positions are recorded once per lane and then replayed instead of searched
   *  (also across pattern changes, which move the recorded positions along). */
  void beginFixedBlock(int lane = 0);
  void endFixedBlock(int lane = 0);
  /** Makes room in the pattern for a term over these slots (its entries wherever addLocal
   *  would put them, value 0), to be merged by commitPattern(); values are unchanged. */
  void reserve(const Slot* slotList, int slotCount);
  static constexpr int kMaxReserveSlots = 6;  ///< a connection's: the most a coupling term has
  /** Whether the pattern holds every entry a term over these slots would add. */
  bool covers(const Slot* slotList, int slotCount) const;
  /** Whether terms added so far fell outside the pattern (commitPattern() would change it). */
  bool hasPendingEntries() const;
  /** Merges entries that fell outside the pattern; shrinks a pattern that has become mostly
   *  unused. Returns true when the pattern changed. */
  bool finish();
  /** Merges the entries so far that fell outside the pattern (no shrinking), so that the
   *  pattern can be analysed while terms whose entries are in it already are added. Returns
   *  true when the pattern changed. */
  bool commitPattern();

  const Eigen::VectorXd& gradient() const { return gradient_; }
  /** The assembled Hessian, lower triangle. */
  const Eigen::SparseMatrix<double>& lower() const { return matrix_; }
  /** Its values, for changes in place (held DOFs) after finish(). */
  double* values() { return matrix_.valuePtr(); }
  HessianModel model() const { return model_; }
  /** Index of entry (row, col) in lower().valuePtr(), or -1. */
  int find(int row, int col) const;

private:
  enum class Mode { Search, Record, Replay };
  struct Lane {
    Mode mode = Mode::Search;
    std::vector<int> cache;
    std::size_t cursor = 0;
    bool cacheValid = false, recordFailed = false;
    std::vector<Eigen::Triplet<double>> pending;
  };
  int position(int row, int col, Lane& lane);  // value index via the replay cache or a search; -1 if absent
  void addTo(int row, int col, double v, Lane& lane);
  void addBlockTo(int r, int c, const Eigen::Matrix2d& R, Lane& lane);
  bool merge(bool shrink);
  /** The surface term of one energy at `vertex` for its block, or (ProjectedSurface) nothing
   *  now and its gradient gathered for finish(). */
  Eigen::Matrix2d surfaceTerm(int vertex, const Eigen::Vector3d& g, const VertexFrame& f);
  /** ProjectedSurface: each free vertex's gathered term, projected, into its diagonal block. */
  void addProjectedSurfaceTerms();
  // Adds block B (rows of DOF pair x, columns of pair y) where it belongs in the lower triangle.
  void addPair(int x, int y, const Eigen::Matrix2d& B, Lane& lane) {
    if (x >= y) addBlockTo(x, y, B, lane);
    else addBlockTo(y, x, B.transpose(), lane);
  }
  const DofLayout* layout_ = nullptr;
  const std::vector<VertexFrame>* frames_ = nullptr;
  HessianModel model_ = HessianModel::Exact;
  // Calls visit(row, col) for each lower-triangle entry of a term over the slots; stops, and
  // returns false, when visit does.
  template <class Visit>
  bool forEachEntry(const Slot* slotList, int slotCount, Visit&& visit) const;
  Eigen::VectorXd gradient_;
  Eigen::SparseMatrix<double> matrix_;
  std::vector<char> touched_;
  std::vector<Eigen::Vector3d> surfaceGradient_;  ///< ProjectedSurface: per vertex, sum of dE/dx
  std::vector<Lane> lanes_ = std::vector<Lane>(1);
};

}  // namespace cw::core
