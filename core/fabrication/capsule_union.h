#pragma once
#include "core/fabrication/solid_mesh.h"
#include "core/fabrication/space_curves.h"

#include <functional>
#include <optional>
#include <vector>

namespace cw::core {

/** How the union of capsules is turned into a surface: a narrow-band signed distance field on
 *  an OpenVDB grid, contoured by tools::volumeToMesh. */
struct VoxelMeshOptions {
  double voxelSize = 0.0;  ///< mm, must be positive
  /** OpenVDB's adaptivity in [0, 1]: 0 keeps one vertex per surface voxel, more merges voxels
   *  where the surface is flat (fewer triangles). */
  double adaptivity = 0.0;
  /** Shift of the grid in voxels (each component in [0, 1)): a second try on another lattice. */
  Eigen::Vector3d gridOffset = Eigen::Vector3d::Zero();
  int threads = 0;  ///< 0: all cores
  /** Move the contour's vertices onto the exact union of capsules (see capsule_union.cpp). */
  bool projectToSurface = true;
};

/** What meshing `capsules` at `voxelSize` is expected to need: the narrow band's voxels, the
 *  triangles and the peak memory of the whole export (field, mesh and its checks), in bytes.
 *  An upper estimate, cheap to compute, so an impossible request is refused before anything
 *  is allocated. */
struct MeshingEstimate {
  double voxels = 0.0;
  double triangles = 0.0;
  double bytes = 0.0;
};
MeshingEstimate estimateMeshing(const std::vector<Capsule>& capsules, double voxelSize);

/** The surface of the union of the capsules, outward oriented. `progress` (may be empty) is
 *  called on the calling thread with the fraction done; returning false cancels, and the
 *  function then returns nothing. Throws InputError for a bad voxel size or no capsules. */
std::optional<SolidMesh> meshCapsuleUnion(const std::vector<Capsule>& capsules, const VoxelMeshOptions& options,
                                          const std::function<bool(double)>& progress = {});

}  // namespace cw::core
