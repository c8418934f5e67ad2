#include "core/mesh/sample_meshes.h"

#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace cw::core {
namespace {

ControlMesh toMesh(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& f) {
  ControlMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.vertices.row(i) = v[i].transpose();
  m.faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.faces.row(i) << f[i][0], f[i][1], f[i][2];
  return m;
}

}  // namespace

ControlMesh makeIcosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto k = std::minmax(a, b);
      auto it = mid.find(k);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[k] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f.swap(next);
  }
  return toMesh(v, f);
}

ControlMesh makeTorus(double majorRadius, double minorRadius, int ringSegments, int tubeSegments) {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> f;
  for (int i = 0; i < ringSegments; ++i) {
    const double a = 2 * M_PI * i / ringSegments;
    for (int j = 0; j < tubeSegments; ++j) {
      const double b = 2 * M_PI * j / tubeSegments;
      const double r = majorRadius + minorRadius * std::cos(b);
      v.emplace_back(r * std::cos(a), r * std::sin(a), minorRadius * std::sin(b));
    }
  }
  auto id = [&](int i, int j) { return (i % ringSegments) * tubeSegments + (j % tubeSegments); };
  for (int i = 0; i < ringSegments; ++i)
    for (int j = 0; j < tubeSegments; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return toMesh(v, f);
}

ControlMesh makeDiskPatch(int rings, double dome) {
  // Triangular lattice points within hexagonal distance `rings` of the origin.
  std::vector<Eigen::Vector3d> v;
  std::map<std::pair<int, int>, int> index;
  const Eigen::Vector2d e1(1, 0), e2(0.5, std::sqrt(3.0) / 2);
  for (int a = -rings; a <= rings; ++a)
    for (int b = -rings; b <= rings; ++b) {
      if (std::abs(a) > rings || std::abs(b) > rings || std::abs(a + b) > rings) continue;
      const Eigen::Vector2d p = (a * e1 + b * e2) / rings;
      index[{a, b}] = static_cast<int>(v.size());
      v.emplace_back(p.x(), p.y(), dome * (1.0 - p.squaredNorm()));
    }
  std::vector<std::array<int, 3>> f;
  for (const auto& [ab, i] : index) {
    const auto [a, b] = ab;
    auto right = index.find({a + 1, b}), up = index.find({a, b + 1}), diag = index.find({a - 1, b + 1});
    if (right != index.end() && up != index.end()) f.push_back({i, right->second, up->second});
    if (up != index.end() && diag != index.end()) f.push_back({i, up->second, diag->second});
  }
  return toMesh(v, f);
}

}  // namespace cw::core
