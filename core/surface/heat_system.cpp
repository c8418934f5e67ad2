#include "core/surface/heat_system.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace cw::core {
namespace {

// CGAL adds this to the Laplacian's diagonal once per triangle corner (keeps L definite).
constexpr double kLaplacianShift = 1e-8;

using Sparse = Eigen::SparseMatrix<double>;

int indexIn(const std::vector<int>& sorted, int x) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), x);
  return it != sorted.end() && *it == x ? static_cast<int>(it - sorted.begin()) : -1;
}

}  // namespace

std::vector<HeatPiece> HeatSystem::pieces(const IntrinsicTriangulation& m, const std::vector<int>& faces,
                                          const std::vector<int>& seeds) {
  std::vector<int> vertices;
  for (int f : faces)
    for (int v : m.triangles[static_cast<std::size_t>(f)]) vertices.push_back(v);
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  // Union-find over the corners, the vertices numbered by their rank in the sorted set.
  std::vector<int> parent(vertices.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto root = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i)
      i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  };
  std::vector<std::array<int, 3>> ranks;
  for (int f : faces) {
    const auto& c = m.triangles[static_cast<std::size_t>(f)];
    ranks.push_back({indexIn(vertices, c[0]), indexIn(vertices, c[1]), indexIn(vertices, c[2])});
    parent[static_cast<std::size_t>(root(ranks.back()[1]))] = root(ranks.back()[0]);
    parent[static_cast<std::size_t>(root(ranks.back()[2]))] = root(ranks.back()[0]);
  }
  std::map<int, HeatPiece> byRoot;  // ordered by root: deterministic
  for (std::size_t k = 0; k < seeds.size(); ++k)
    if (const int v = indexIn(vertices, seeds[k]); v >= 0) byRoot[root(v)].seeds.push_back(static_cast<int>(k));
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (auto it = byRoot.find(root(static_cast<int>(i))); it != byRoot.end()) it->second.vertices.push_back(vertices[i]);
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (auto it = byRoot.find(root(ranks[f][0])); it != byRoot.end()) it->second.faces.push_back(faces[f]);
  std::vector<HeatPiece> out;
  for (auto& [r, piece] : byRoot) out.push_back(std::move(piece));
  return out;
}

HeatSystem::HeatSystem(const IntrinsicTriangulation& m, double timeStep, const HeatPiece& piece)
    : vertices_(piece.vertices) {
  const int n = size();
  if (n == 0 || piece.faces.empty()) throw InputError("heat method: the piece has no triangles");
  std::vector<Eigen::Triplet<double>> laplacian;
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(n);
  for (int f : piece.faces) {
    const auto& c = m.triangles[static_cast<std::size_t>(f)];
    const PlanarTriangle t = layOut(m.lengths[static_cast<std::size_t>(f)]);
    std::array<Corner, 3> corners;
    for (int k = 0; k < 3; ++k) corners[static_cast<std::size_t>(k)].vertex = local(c[static_cast<std::size_t>(k)]);
    for (int k = 0; k < 3; ++k) {
      const int j = (k + 1) % 3, o = (k + 2) % 3;
      const int a = corners[static_cast<std::size_t>(k)].vertex, b = corners[static_cast<std::size_t>(j)].vertex;
      const double w = 0.5 * t.cot[o];  // the edge a-b, across the angle at o
      laplacian.emplace_back(a, b, -w), laplacian.emplace_back(b, a, -w);
      laplacian.emplace_back(a, a, w + kLaplacianShift), laplacian.emplace_back(b, b, w);
      mass[a] += t.area / 3.0;
      const Eigen::Vector2d e = t.p[o] - t.p[j];  // the edge opposite corner k, counter-clockwise
      corners[static_cast<std::size_t>(k)].gradient = Eigen::Vector2d(-e.y(), e.x());
      corners[static_cast<std::size_t>(k)].divergence = 0.5 * (t.cot[o] * (t.p[j] - t.p[k]) + t.cot[j] * (t.p[o] - t.p[k]));
    }
    faces_.push_back(corners);
  }
  Sparse L(n, n);
  L.setFromTriplets(laplacian.begin(), laplacian.end());
  Sparse lower = L.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  Sparse heat = timeStep * lower;  // M + t L: the same pattern, the mass matrix is diagonal
  for (int i = 0; i < n; ++i) heat.coeffRef(i, i) += mass[i];
  poisson_.analyze(lower);
  heat_ = poisson_;
  if (!heat_.factorize(heat.valuePtr()) || !poisson_.factorize(lower.valuePtr()))
    throw InputError("heat method: the system of a piece of the surface is not positive definite");
}

int HeatSystem::local(int vertex) const { return indexIn(vertices_, vertex); }

HeatSystem::RowMajorMatrix HeatSystem::potentials(std::span<const int> sources, std::span<const int> wanted) const {
  Scratch scratch;
  potentials(sources, wanted, scratch);
  return std::move(scratch.potential);
}

const HeatSystem::RowMajorMatrix& HeatSystem::potentials(std::span<const int> sources, std::span<const int> wanted,
                                                          Scratch& scratch) const {
  const int n = size();
  const Eigen::Index k = static_cast<Eigen::Index>(sources.size());
  RowMajorMatrix& u = scratch.heat;
  u.setZero(n, k);
  for (Eigen::Index j = 0; j < k; ++j) u(sources[static_cast<std::size_t>(j)], j) = 1.0;
  heat_.solveInPlace(u);
  // Per triangle and source: the heat's unit gradient (towards the source), then its divergence.
  RowMajorMatrix& div = scratch.potential;
  div.setZero(n, k);
  for (const auto& face : faces_) {
    const double* u0 = u.row(face[0].vertex).data();
    const double* u1 = u.row(face[1].vertex).data();
    const double* u2 = u.row(face[2].vertex).data();
    double* d0 = div.row(face[0].vertex).data();
    double* d1 = div.row(face[1].vertex).data();
    double* d2 = div.row(face[2].vertex).data();
    for (Eigen::Index j = 0; j < k; ++j) {
      const double a = std::abs(u0[j]), b = std::abs(u1[j]), c = std::abs(u2[j]);
      const double gx = a * face[0].gradient.x() + b * face[1].gradient.x() + c * face[2].gradient.x();
      const double gy = a * face[0].gradient.y() + b * face[1].gradient.y() + c * face[2].gradient.y();
      const double norm = std::sqrt(gx * gx + gy * gy);
      if (!(norm > 0)) continue;  // no heat reached this triangle
      const double x = gx / norm, y = gy / norm;
      d0[j] += x * face[0].divergence.x() + y * face[0].divergence.y();
      d1[j] += x * face[1].divergence.x() + y * face[1].divergence.y();
      d2[j] += x * face[2].divergence.x() + y * face[2].divergence.y();
    }
  }
  poisson_.solveInPlace(div, wanted);
  return div;
}

std::vector<double> HeatSystem::distances(int source) const {
  const RowMajorMatrix phi = potentials(std::span(&source, 1));
  std::vector<double> d(static_cast<std::size_t>(size()));
  for (int v = 0; v < size(); ++v) d[static_cast<std::size_t>(v)] = distance(phi(v, 0), phi(source, 0));
  return d;
}

}  // namespace cw::core
