#include "core/fabrication/solid_mesh.h"

#include <numeric>

namespace cw::core {
namespace {

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i)
    i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
  return i;
}

}  // namespace

double signedVolume(const SolidMesh& mesh) {
  double six = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    six += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return six / 6.0;
}

int fillVoids(SolidMesh& mesh) {
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) parent[static_cast<std::size_t>(findRoot(parent, t[k]))] = findRoot(parent, t[0]);
  std::vector<double> volume(static_cast<std::size_t>(n), 0.0);  // by root vertex
  for (const Eigen::Vector3i& t : mesh.triangles)
    volume[static_cast<std::size_t>(findRoot(parent, t[0]))] +=
        mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  int voids = 0;
  for (int v = 0; v < n; ++v) voids += findRoot(parent, v) == v && volume[static_cast<std::size_t>(v)] < 0;
  std::vector<int> index(static_cast<std::size_t>(n), -1);
  SolidMesh kept;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (volume[static_cast<std::size_t>(findRoot(parent, t[0]))] < 0) continue;
    Eigen::Vector3i u;
    for (int k = 0; k < 3; ++k) {
      int& slot = index[static_cast<std::size_t>(t[k])];
      if (slot < 0) {
        slot = static_cast<int>(kept.vertices.size());
        kept.vertices.push_back(mesh.vertices[static_cast<std::size_t>(t[k])]);
      }
      u[k] = slot;
    }
    kept.triangles.push_back(u);
  }
  mesh = std::move(kept);
  return voids;
}

}  // namespace cw::core
