#pragma once
#include <Eigen/Core>

namespace cw::core {

using VertexMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using FaceMatrix = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/** A validated triangle control mesh: every face a non-degenerate triangle, every edge and
 *  vertex manifold, orientation consistent. Boundaries and several components are allowed.
 *  Only functions in mesh_import / mesh_validation produce one from untrusted data. */
struct ControlMesh {
  VertexMatrix vertices;  ///< n x 3 positions
  FaceMatrix faces;       ///< m x 3 vertex indices, counter-clockwise seen from outside

  int vertexCount() const { return static_cast<int>(vertices.rows()); }
  int faceCount() const { return static_cast<int>(faces.rows()); }
  bool empty() const { return faces.rows() == 0; }
  bool operator==(const ControlMesh& o) const {
    return vertices.rows() == o.vertices.rows() && faces.rows() == o.faces.rows() &&
           vertices == o.vertices && faces == o.faces;
  }
};

}  // namespace cw::core
