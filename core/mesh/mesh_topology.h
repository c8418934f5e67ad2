#pragma once
#include "core/mesh/control_mesh.h"

#include <array>
#include <map>
#include <optional>
#include <vector>

namespace cw::core {

/** For face f and its local edge i (from corner i to corner (i+1)%3): the face across it and
 *  that face's local edge index, or -1 on a boundary. */
struct FaceAdjacency {
  std::vector<std::array<int, 3>> neighbourFace;
  std::vector<std::array<int, 3>> neighbourEdge;
};
FaceAdjacency computeFaceAdjacency(const ControlMesh& mesh);

/** Counts and shape facts of a control mesh, as reported by `curvework-cli info`. */
struct MeshTopology {
  int vertexCount = 0, faceCount = 0, edgeCount = 0;
  int boundaryEdgeCount = 0, boundaryLoops = 0, components = 0;
  int eulerCharacteristic = 0;
  bool closed = false;
  std::optional<int> genus;            ///< total genus, only for closed meshes
  std::map<int, int> valenceHistogram; ///< valence -> number of vertices
  Eigen::Vector3d bboxMin = Eigen::Vector3d::Zero(), bboxMax = Eigen::Vector3d::Zero();
};
MeshTopology analyzeTopology(const ControlMesh& mesh);

/** Vertex valences (number of incident edges). */
std::vector<int> vertexValences(const ControlMesh& mesh);

}  // namespace cw::core
