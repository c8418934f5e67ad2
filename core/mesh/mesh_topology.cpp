#include "core/mesh/mesh_topology.h"

#include <numeric>
#include <unordered_map>

namespace cw::core {
namespace {

std::uint64_t edgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

FaceAdjacency computeFaceAdjacency(const ControlMesh& mesh) {
  const int m = mesh.faceCount();
  FaceAdjacency adj;
  adj.neighbourFace.assign(m, {-1, -1, -1});
  adj.neighbourEdge.assign(m, {-1, -1, -1});
  // Directed edge (a -> b) to (face, local edge). A valid mesh has each directed edge once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(3 * m);
  for (int f = 0; f < m; ++f)
    for (int i = 0; i < 3; ++i)
      directed[edgeKey(mesh.faces(f, i), mesh.faces(f, (i + 1) % 3))] = 3 * f + i;
  for (int f = 0; f < m; ++f)
    for (int i = 0; i < 3; ++i) {
      auto it = directed.find(edgeKey(mesh.faces(f, (i + 1) % 3), mesh.faces(f, i)));
      if (it == directed.end()) continue;
      adj.neighbourFace[f][i] = it->second / 3;
      adj.neighbourEdge[f][i] = it->second % 3;
    }
  return adj;
}

std::vector<int> vertexValences(const ControlMesh& mesh) {
  std::vector<int> valence(mesh.vertexCount(), 0);
  const FaceAdjacency adj = computeFaceAdjacency(mesh);
  for (int f = 0; f < mesh.faceCount(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int nb = adj.neighbourFace[f][i];
      // Count each interior edge once (from the lower face index), boundary edges always.
      if (nb >= 0 && nb < f) continue;
      ++valence[mesh.faces(f, i)];
      ++valence[mesh.faces(f, (i + 1) % 3)];
    }
  return valence;
}

MeshTopology analyzeTopology(const ControlMesh& mesh) {
  MeshTopology t;
  t.vertexCount = mesh.vertexCount();
  t.faceCount = mesh.faceCount();
  const FaceAdjacency adj = computeFaceAdjacency(mesh);

  int interiorHalfEdges = 0;
  std::vector<int> parent(t.vertexCount);
  std::iota(parent.begin(), parent.end(), 0);
  std::unordered_map<int, int> boundaryNext;  // boundary loops: vertex -> next boundary vertex
  for (int f = 0; f < t.faceCount; ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = mesh.faces(f, i), b = mesh.faces(f, (i + 1) % 3);
      parent[findRoot(parent, a)] = findRoot(parent, b);
      if (adj.neighbourFace[f][i] >= 0) {
        ++interiorHalfEdges;
      } else {
        ++t.boundaryEdgeCount;
        boundaryNext[b] = a;
      }
    }
  t.edgeCount = interiorHalfEdges / 2 + t.boundaryEdgeCount;

  std::vector<bool> referenced(t.vertexCount, false);
  for (int f = 0; f < t.faceCount; ++f)
    for (int i = 0; i < 3; ++i) referenced[mesh.faces(f, i)] = true;
  for (int v = 0; v < t.vertexCount; ++v)
    if (referenced[v] && findRoot(parent, v) == v) ++t.components;

  // Manifold boundaries are disjoint cycles, so following next pointers walks each loop once.
  std::unordered_map<int, bool> visited;
  for (const auto& [start, next] : boundaryNext) {
    if (visited[start]) continue;
    ++t.boundaryLoops;
    for (int v = start; !visited[v]; v = boundaryNext[v]) visited[v] = true;
  }

  t.closed = t.boundaryEdgeCount == 0;
  t.eulerCharacteristic = t.vertexCount - t.edgeCount + t.faceCount;
  if (t.closed) t.genus = (2 * t.components - t.eulerCharacteristic) / 2;
  for (int v : vertexValences(mesh)) ++t.valenceHistogram[v];
  if (t.vertexCount > 0) {
    t.bboxMin = mesh.vertices.colwise().minCoeff().transpose();
    t.bboxMax = mesh.vertices.colwise().maxCoeff().transpose();
  }
  return t;
}

}  // namespace cw::core
