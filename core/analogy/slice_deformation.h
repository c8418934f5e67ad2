#pragma once
// The surface follows its filtered slices (seed paper 002_*, section 4.2, equations 1 and 2).
#include "core/analogy/mesh_slices.h"

#include <Eigen/Core>
#include <vector>

namespace cw::core {

/** One filtered slice: where the analogy moved each of its samples (u' - u), and its radius of
 *  influence r_c. */
struct SliceDisplacement {
  std::vector<Eigen::Vector3d> displacement;  ///< one per sample of the slice
  double radius = 0;
};

struct DeformationReport {
  int moved = 0;            ///< vertices that moved at all
  double largestMove = 0;   ///< the longest vertex move
};

/** Beyond this many radii a slice has no influence (its Gaussian weight is below 1.2%). */
constexpr double kInfluenceRadii = 3.0;

/** Moves the vertices of `mesh` after its slices (eq. 1 and 2): for each slice c, the nearest
 *  slice sample u and the distance d_c come from shortest paths along the mesh's edges, grown
 *  from the slice's samples (the seed's own approximation of geodesic distance; unlike the heat
 *  method it needs no solve, stops at 3 r_c, and gives the path that carries the frame). The
 *  curve tangent is parallel-transported along that path (each step rotated by the turn of the
 *  vertex normal), so M_v = [t_v b_v n_v]^T, and
 *     v_c = v + w_c M_v^T M_u (u' - u),  w_c = exp(-(d_c / r_c)^2 / 2),  v' = sum w_c v_c / sum w_c.
 *  Vertices outside `vertexInRegion` (empty: everywhere) and beyond 3 r_c of every slice keep
 *  their positions bit for bit; connectivity is unchanged. The result is the same for any
 *  `threads`. Throws InputError for mismatched sizes or a radius that is not positive. */
VertexMatrix deformBySlices(const ControlMesh& mesh, const std::vector<Slice>& slices,
                            const std::vector<SliceDisplacement>& moves, const std::vector<char>& vertexInRegion,
                            int threads, DeformationReport* report = nullptr);

/** The unit surface normal at a slice sample (the vertex normals along its edge, blended). */
Eigen::Vector3d sampleNormal(const std::vector<Eigen::Vector3d>& vertexNormals, const SliceSample& s);

/** The unit tangent of slice sample k (central difference, one-sided at an open end), made
 *  perpendicular to `normal`. */
Eigen::Vector3d sampleTangent(const Slice& slice, std::size_t k, const Eigen::Vector3d& normal);

}  // namespace cw::core
