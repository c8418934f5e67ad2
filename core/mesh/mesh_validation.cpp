#include "core/mesh/mesh_validation.h"

#include "core/util/input_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>

namespace cw::core {
namespace {


void checkVertices(const std::vector<Eigen::Vector3d>& vertices) {
  if (vertices.empty()) throw InputError("the mesh has no vertices");
  for (std::size_t v = 0; v < vertices.size(); ++v)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(vertices[v][c])) {
        std::ostringstream s;
        s << "vertex " << v << " has a non-finite coordinate (" << vertices[v][c] << ")";
        throw InputError(s.str());
      }
}

void checkPolygon(const std::vector<int>& poly, std::size_t face, std::size_t vertexCount) {
  if (poly.size() < 3) {
    std::ostringstream s;
    s << "face " << face << " has only " << poly.size() << " vertices (a face needs at least 3)";
    throw InputError(s.str());
  }
  for (int idx : poly)
    if (idx < 0 || static_cast<std::size_t>(idx) >= vertexCount) {
      std::ostringstream s;
      s << "face " << face << " refers to vertex " << idx << ", but the mesh has only "
        << vertexCount << " vertices (indices 0.." << vertexCount - 1 << ")";
      throw InputError(s.str());
    }
  std::vector<int> sorted = poly;
  std::sort(sorted.begin(), sorted.end());
  auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end()) {
    std::ostringstream s;
    s << "face " << face << " uses vertex " << *dup << " more than once";
    throw InputError(s.str());
  }
}

std::uint64_t key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

/** Edges shared by more than two faces, or used twice in the same direction. */
void checkEdges(const FaceMatrix& faces, const std::vector<int>& sourceFace) {
  std::unordered_map<std::uint64_t, std::vector<int>> undirected;
  std::unordered_map<std::uint64_t, int> directed;
  undirected.reserve(3 * faces.rows());
  for (int f = 0; f < faces.rows(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = faces(f, i), b = faces(f, (i + 1) % 3);
      undirected[key(std::min(a, b), std::max(a, b))].push_back(f);
    }
  for (const auto& [k, fs] : undirected)
    if (fs.size() > 2) {
      std::ostringstream s;
      s << "non-manifold edge (" << (k >> 32) << ", " << (k & 0xffffffffu) << ") is shared by "
        << fs.size() << " faces (";
      for (std::size_t j = 0; j < fs.size(); ++j) s << (j ? ", " : "") << sourceFace[fs[j]];
      s << ")";
      throw InputError(s.str());
    }
  for (int f = 0; f < faces.rows(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = faces(f, i), b = faces(f, (i + 1) % 3);
      auto [it, fresh] = directed.emplace(key(a, b), f);
      if (!fresh) {
        std::ostringstream s;
        s << "faces " << sourceFace[it->second] << " and " << sourceFace[f] << " both run along edge ("
          << a << ", " << b << ") in the same direction: inconsistent orientation or a duplicated face";
        throw InputError(s.str());
      }
    }
}

/** A manifold vertex's faces form a single fan (a disk, or a half-disk on a boundary). */
void checkVertexFans(const FaceMatrix& faces, int vertexCount) {
  std::vector<std::vector<int>> incident(vertexCount);
  for (int f = 0; f < faces.rows(); ++f)
    for (int i = 0; i < 3; ++i) incident[faces(f, i)].push_back(f);
  for (int v = 0; v < vertexCount; ++v) {
    const auto& fs = incident[v];
    if (fs.size() < 2) continue;
    // Union faces around v that share an edge (v, w).
    std::vector<int> parent(fs.size());
    for (std::size_t j = 0; j < fs.size(); ++j) parent[j] = static_cast<int>(j);
    auto root = [&](int j) { while (parent[j] != j) j = parent[j] = parent[parent[j]]; return j; };
    std::map<int, int> firstWithNeighbour;  // other vertex w -> first fan face touching (v, w)
    for (std::size_t j = 0; j < fs.size(); ++j)
      for (int i = 0; i < 3; ++i) {
        const int w = faces(fs[j], i);
        if (w == v) continue;
        auto [it, fresh] = firstWithNeighbour.emplace(w, static_cast<int>(j));
        if (!fresh) parent[root(static_cast<int>(j))] = root(it->second);
      }
    int fans = 0;
    for (std::size_t j = 0; j < fs.size(); ++j) fans += root(static_cast<int>(j)) == static_cast<int>(j);
    if (fans > 1) {
      std::ostringstream s;
      s << "non-manifold vertex " << v << ": its faces form " << fans
        << " separate fans (surfaces touching at a single point)";
      throw InputError(s.str());
    }
  }
}

}  // namespace

ControlMesh controlMeshFromSoup(const PolygonSoup& soup, MeshBuildNotes* notes) {
  checkVertices(soup.vertices);
  if (soup.polygons.empty()) throw InputError("the mesh has no faces");

  std::vector<std::array<int, 3>> triangles;
  std::vector<int> sourceFace;  // triangle -> polygon index in the file, for messages
  int split = 0;
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& poly = soup.polygons[f];
    checkPolygon(poly, f, soup.vertices.size());
    if (poly.size() > 3) ++split;
    for (std::size_t j = 1; j + 1 < poly.size(); ++j) {
      const std::array<int, 3> t{poly[0], poly[j], poly[j + 1]};
      if (hasZeroArea(soup.vertices[t[0]], soup.vertices[t[1]], soup.vertices[t[2]])) {
        std::ostringstream s;
        s << "face " << f << " has zero area (vertices " << t[0] << ", " << t[1] << ", " << t[2]
          << " are collinear or coincide)";
        throw InputError(s.str());
      }
      triangles.push_back(t);
      sourceFace.push_back(static_cast<int>(f));
    }
  }

  // Drop vertices no face uses: they carry no surface and would confuse subdivision.
  std::vector<int> newIndex(soup.vertices.size(), -1);
  for (const auto& t : triangles)
    for (int v : t) newIndex[v] = 0;
  int kept = 0;
  for (int& idx : newIndex)
    if (idx == 0) idx = kept++;

  ControlMesh mesh;
  mesh.vertices.resize(kept, 3);
  for (std::size_t v = 0; v < soup.vertices.size(); ++v)
    if (newIndex[v] >= 0) mesh.vertices.row(newIndex[v]) = soup.vertices[v].transpose();
  mesh.faces.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int i = 0; i < 3; ++i) mesh.faces(f, i) = newIndex[triangles[f][i]];

  // Report in the file's own vertex numbering when nothing was renumbered.
  if (kept == static_cast<int>(soup.vertices.size())) {
    checkEdges(mesh.faces, sourceFace);
    checkVertexFans(mesh.faces, kept);
  } else {
    FaceMatrix original(mesh.faces.rows(), 3);
    for (std::size_t f = 0; f < triangles.size(); ++f)
      for (int i = 0; i < 3; ++i) original(f, i) = triangles[f][i];
    checkEdges(original, sourceFace);
    checkVertexFans(original, static_cast<int>(soup.vertices.size()));
  }

  if (notes) {
    notes->polygonsTriangulated = split;
    notes->unreferencedVerticesRemoved = static_cast<int>(soup.vertices.size()) - kept;
    if (split > 0)
      notes->messages.push_back("triangulated " + std::to_string(split) +
                                " polygon faces (Loop subdivision needs triangles)");
    if (notes->unreferencedVerticesRemoved > 0)
      notes->messages.push_back("removed " + std::to_string(notes->unreferencedVerticesRemoved) +
                                " vertices that no face uses");
  }
  return mesh;
}

void validateControlMesh(const ControlMesh& mesh) {
  PolygonSoup soup;
  soup.vertices.reserve(mesh.vertexCount());
  for (int v = 0; v < mesh.vertexCount(); ++v) soup.vertices.emplace_back(mesh.vertices.row(v).transpose());
  soup.polygons.reserve(mesh.faceCount());
  for (int f = 0; f < mesh.faceCount(); ++f)
    soup.polygons.push_back({mesh.faces(f, 0), mesh.faces(f, 1), mesh.faces(f, 2)});
  MeshBuildNotes notes;
  controlMeshFromSoup(soup, &notes);
  if (notes.unreferencedVerticesRemoved > 0)
    throw InputError(std::to_string(notes.unreferencedVerticesRemoved) + " vertices are used by no face");
}

// Twice the area is compared with the longest edge squared, so the test is scale free.
bool hasZeroArea(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double longest =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest == 0.0 || (b - a).cross(c - a).norm() <= 1e-12 * longest;
}

}  // namespace cw::core
