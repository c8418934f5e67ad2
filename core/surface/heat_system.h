#pragma once
#include "core/solver/supernodal_cholesky.h"
#include "core/surface/intrinsic_triangulation.h"

#include <span>
#include <vector>

namespace cw::core {

/** A connected piece of an intrinsic triangulation: its vertices (sorted), its triangles
 *  (sorted) and the seeds it holds (indices into the seed list it was found for). */
struct HeatPiece {
  std::vector<int> vertices, faces, seeds;
};

/** The heat method's two systems (Crane et al. 2013) on a piece of an intrinsic triangulation,
 *  factorised once: (M + t L) u = delta and L phi = div X, with CGAL's mass matrix (a third of
 *  each triangle's area per corner), cotangent Laplacian (with its 1e-8 per corner that makes L
 *  definite) and unscaled source, so that it gives the distances of CGAL's heat method
 *  (intrinsic Delaunay) to rounding. Const members are safe to call from several threads. */
class HeatSystem {
public:
  using RowMajorMatrix = SupernodalCholesky::RowMajorMatrix;

  /** `piece` as pieces() gives it. Throws InputError when a system is not positive definite. */
  HeatSystem(const IntrinsicTriangulation& m, double timeStep, const HeatPiece& piece);

  /** The connected pieces of the triangles `faces` (sorted) that hold a seed, in order. */
  static std::vector<HeatPiece> pieces(const IntrinsicTriangulation& m, const std::vector<int>& faces,
                                       const std::vector<int>& seeds);

  int size() const { return static_cast<int>(vertices_.size()); }
  /** The local index of a triangulation vertex, -1 when the piece does not hold it. */
  int local(int vertex) const;

  /** Column j: the heat method's potential phi for local vertex sources[j] alone, all of them
   *  in one pass; |phi - phi(source)| is the distance (see distance()). With `wanted` local
   *  vertices (which must include the sources), only their rows are computed. */
  RowMajorMatrix potentials(std::span<const int> sources, std::span<const int> wanted = {}) const;
  /** Buffers for potentials: kept from one block of sources to the next, they save allocating
   *  and faulting in two matrices of the piece's size per block. */
  struct Scratch {
    RowMajorMatrix heat, potential;
  };
  /** The same into scratch.potential (returned). */
  const RowMajorMatrix& potentials(std::span<const int> sources, std::span<const int> wanted, Scratch& scratch) const;
  /** Distances from local vertex `source` to every local vertex. */
  std::vector<double> distances(int source) const;
  /** As CGAL reads a distance off the potential: |phi - phi(source)|, exactly 0 when equal. */
  static double distance(double phi, double phiAtSource) { return phi == phiAtSource ? 0.0 : std::abs(phi - phiAtSource); }

private:
  /** Per triangle corner: its share of the heat's gradient (per unit heat, times twice the
   *  area, which the normalisation drops) and the weights of the divergence it receives. */
  struct Corner {
    int vertex;
    Eigen::Vector2d gradient, divergence;
  };
  std::vector<int> vertices_;
  std::vector<std::array<Corner, 3>> faces_;
  SupernodalCholesky heat_, poisson_;
};

}  // namespace cw::core
