#pragma once
#include "core/mesh/control_mesh.h"
#include "core/mesh/polygon_soup.h"

#include <string>
#include <vector>

namespace cw::core {

/** What building a control mesh changed on the way, for the status bar and `info`. */
struct MeshBuildNotes {
  int polygonsTriangulated = 0;   ///< faces with more than three corners, split into fans
  int unreferencedVerticesRemoved = 0;
  std::vector<std::string> messages;
};

/** Validates raw reader output and turns it into a triangle control mesh. Throws InputError
 *  naming the first problem and its element (0-based vertex / face indices of the file):
 *  no vertices or faces, non-finite coordinates, out-of-range or repeated indices, faces with
 *  fewer than three corners, zero-area faces, non-manifold edges or vertices, inconsistent
 *  orientation. Nothing is returned half-built. */
ControlMesh controlMeshFromSoup(const PolygonSoup& soup, MeshBuildNotes* notes = nullptr);

/** The triangle's area is zero for validation: scale free, against its longest edge squared. */
bool hasZeroArea(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/** The same checks on an existing triangle mesh (e.g. one read from a project file). */
void validateControlMesh(const ControlMesh& mesh);

}  // namespace cw::core
