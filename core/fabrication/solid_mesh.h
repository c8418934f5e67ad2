#pragma once
#include <Eigen/Geometry>
#include <vector>

namespace cw::core {

/** An indexed triangle mesh, counter-clockwise seen from outside. Millimetres when it is a
 *  printable solid. */
struct SolidMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  std::size_t triangleCount() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
};

/** Signed volume by the divergence theorem (positive for a closed, outward oriented mesh). */
double signedVolume(const SolidMesh& mesh);

/** Removes every connected piece of surface that encloses a negative volume: in an outward
 *  oriented solid these are the walls of closed voids inside it, which a printer cannot empty
 *  (the union of tubes leaves sub-voxel ones where tubes merge). The voids become solid.
 *  Unreferenced vertices are dropped. Returns the number of voids filled. */
int fillVoids(SolidMesh& mesh);

}  // namespace cw::core
