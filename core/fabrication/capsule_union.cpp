// The union of capsules as a narrow-band signed distance field on an OpenVDB grid, contoured
// by OpenVDB. Debian's OpenVDB 10 has no LevelSetTubes.h (it came in 11), so the capsules are
// rasterised here: leaf by leaf, each leaf from the capsules that reach it, in parallel. Every
// leaf is computed alone from the same inputs, so the grid does not depend on the threads.
#include "core/fabrication/capsule_union.h"

#include "core/util/input_error.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace cw::core {
namespace {

using Eigen::Vector3d;
using LeafT = openvdb::FloatTree::LeafNodeType;

/** Voxels of the band outside the surface (OpenVDB's own level-set half width). */
constexpr double kHalfBandVoxels = 3.0;
constexpr int kLeafDim = static_cast<int>(LeafT::DIM);  // 8
/** Half the diagonal of a leaf, from its centre, in voxels. */
const double kLeafHalfDiagonal = 0.5 * std::sqrt(3.0) * kLeafDim;
/** The rasterisation is done in this many slices between progress reports. */
constexpr int kProgressSlices = 32;
/** Fractions of the whole job spent in the phases (for the progress bar only). */
constexpr double kRasterShare = 0.6;
// Memory per unit of work, measured on the packed bunny: a leaf of 512 floats (2 KiB) holds
// about 200 band voxels of a thin tube, so about 11 bytes per band voxel; each triangle costs
// the grid's mesher, our mesh, the CGAL surface mesh and the AABB tree of the checks.
constexpr double kBytesPerBandVoxel = 11.0;
constexpr double kBytesPerTriangle = 450.0;
constexpr double kTrianglesPerSurfaceVoxel = 2.0;
/** Projection onto the exact surface: Newton steps, and how far (voxels) a vertex may move. */
constexpr int kProjectionSteps = 2;
constexpr double kMaxProjectionVoxels = 0.25;
/** A crease: a second surface within this many voxels whose normal differs by over 25 degrees. */
constexpr double kCreaseBandVoxels = 0.5;
const double kCreaseCosine = std::cos(25.0 * M_PI / 180.0);
/** How far toward its neighbours' centroid a vertex that shares its cell moves (separateSheets). */
constexpr double kSheetSeparation = 0.5;

double segmentDistance(const Vector3d& x, const Vector3d& a, const Vector3d& ab, double len2) {
  const double t = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (x - (a + t * ab)).norm();
}

/** A capsule in index space (voxel units, grid offset removed). */
struct IndexCapsule {
  Vector3d a, ab;
  double len2 = 0, radius = 0, reach = 0;  // reach: radius plus the band
};

std::uint64_t leafKey(int i, int j, int k) {
  constexpr std::uint64_t kBias = 1u << 20;
  return ((static_cast<std::uint64_t>(i) + kBias) << 42) | ((static_cast<std::uint64_t>(j) + kBias) << 21) |
         (static_cast<std::uint64_t>(k) + kBias);
}

openvdb::Coord keyOrigin(std::uint64_t key) {
  constexpr std::int64_t kBias = 1 << 20, kMask = (1 << 21) - 1;
  const auto part = [&](int shift) { return static_cast<int>(((key >> shift) & kMask) - kBias) * kLeafDim; };
  return {part(42), part(21), part(0)};
}

/** (leaf key, capsule) for every leaf a capsule's band may reach, sorted by leaf. */
std::vector<std::pair<std::uint64_t, int>> leafCapsulePairs(const std::vector<IndexCapsule>& caps) {
  std::vector<std::vector<std::pair<std::uint64_t, int>>> per(caps.size());
  tbb::parallel_for(std::size_t{0}, caps.size(), [&](std::size_t c) {
    const IndexCapsule& cap = caps[c];
    const Vector3d b = cap.a + cap.ab;
    const Vector3d lo = cap.a.cwiseMin(b).array() - cap.reach, hi = cap.a.cwiseMax(b).array() + cap.reach;
    const Eigen::Vector3i l0 = (lo / kLeafDim).array().floor().cast<int>(), l1 = (hi / kLeafDim).array().floor().cast<int>();
    for (int i = l0.x(); i <= l1.x(); ++i)
      for (int j = l0.y(); j <= l1.y(); ++j)
        for (int k = l0.z(); k <= l1.z(); ++k) {
          const Vector3d centre = Vector3d(i, j, k) * kLeafDim + Vector3d::Constant(0.5 * (kLeafDim - 1));
          if (segmentDistance(centre, cap.a, cap.ab, cap.len2) <= cap.reach + kLeafHalfDiagonal)
            per[c].push_back({leafKey(i, j, k), static_cast<int>(c)});
        }
  });
  std::vector<std::pair<std::uint64_t, int>> all;
  for (auto& p : per) all.insert(all.end(), p.begin(), p.end());
  std::sort(all.begin(), all.end());
  return all;
}

/** One leaf's distances from its capsules (index units times voxel = mm); null if the band
 *  misses it. Interior voxels are kept active too: the tubes are thin, and a filled inside
 *  needs no sign flood fill. */
LeafT* rasteriseLeaf(const openvdb::Coord& origin, const std::pair<std::uint64_t, int>* first,
                     const std::pair<std::uint64_t, int>* last, const std::vector<IndexCapsule>& caps, double voxel,
                     float background) {
  std::array<float, LeafT::SIZE> d;
  d.fill(background);
  const Vector3d o(origin.x(), origin.y(), origin.z());
  for (auto it = first; it != last; ++it) {
    const IndexCapsule& cap = caps[static_cast<std::size_t>(it->second)];
    const Vector3d b = cap.a + cap.ab;
    const Eigen::Vector3i lo = ((cap.a.cwiseMin(b).array() - cap.reach - o.array()).ceil().cast<int>()).max(0);
    const Eigen::Vector3i hi = ((cap.a.cwiseMax(b).array() + cap.reach - o.array()).floor().cast<int>()).min(kLeafDim - 1);
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const double dist = (segmentDistance(o + Vector3d(x, y, z), cap.a, cap.ab, cap.len2) - cap.radius) * voxel;
          float& slot = d[static_cast<std::size_t>((x << 6) | (y << 3) | z)];
          slot = std::min(slot, static_cast<float>(dist));
        }
  }
  LeafT* leaf = nullptr;
  for (openvdb::Index i = 0; i < LeafT::SIZE; ++i) {
    if (d[i] >= background) continue;
    if (!leaf) leaf = new LeafT(origin, background, false);
    leaf->setValueOn(i, d[i]);
  }
  return leaf;
}

std::vector<IndexCapsule> toIndexSpace(const std::vector<Capsule>& capsules, const VoxelMeshOptions& o) {
  std::vector<IndexCapsule> out;
  out.reserve(capsules.size());
  for (const Capsule& c : capsules) {
    IndexCapsule ic;
    ic.a = c.a / o.voxelSize - o.gridOffset;
    ic.ab = (c.b - c.a) / o.voxelSize;
    ic.len2 = ic.ab.squaredNorm();
    ic.radius = c.radius / o.voxelSize;
    ic.reach = ic.radius + kHalfBandVoxels;
    out.push_back(ic);
  }
  return out;
}

/** The capsules near each leaf: (leaf key, capsule) pairs sorted by leaf, and where each
 *  leaf's run of pairs starts (one entry more than there are leaves). */
struct LeafIndex {
  std::vector<IndexCapsule> caps;
  std::vector<std::pair<std::uint64_t, int>> pairs;
  std::vector<std::size_t> starts;

  /** The capsules that may reach index-space point x, as a range of pairs (empty if none). */
  std::pair<std::size_t, std::size_t> near(const Vector3d& x) const {
    const Eigen::Vector3i l = (x / kLeafDim).array().floor().cast<int>();
    const std::uint64_t key = leafKey(l.x(), l.y(), l.z());
    const auto it = std::lower_bound(pairs.begin(), pairs.end(), std::make_pair(key, -1));
    std::size_t b = static_cast<std::size_t>(it - pairs.begin()), e = b;
    while (e < pairs.size() && pairs[e].first == key) ++e;
    return {b, e};
  }
};

LeafIndex indexLeaves(const std::vector<Capsule>& capsules, const VoxelMeshOptions& o) {
  LeafIndex index;
  index.caps = toIndexSpace(capsules, o);
  index.pairs = leafCapsulePairs(index.caps);
  for (std::size_t i = 0; i < index.pairs.size(); ++i)
    if (i == 0 || index.pairs[i].first != index.pairs[i - 1].first) index.starts.push_back(i);
  index.starts.push_back(index.pairs.size());
  return index;
}

/** The grid, or null when cancelled. */
openvdb::FloatGrid::Ptr rasterise(const LeafIndex& index, const VoxelMeshOptions& o,
                                  const std::function<bool(double)>& progress) {
  const float background = static_cast<float>(kHalfBandVoxels * o.voxelSize);
  const auto& pairs = index.pairs;
  const auto& starts = index.starts;
  const std::size_t leaves = starts.size() - 1;
  std::vector<LeafT*> built(leaves, nullptr);
  for (int slice = 0; slice < kProgressSlices; ++slice) {
    const std::size_t s0 = leaves * slice / kProgressSlices, s1 = leaves * (slice + 1) / kProgressSlices;
    tbb::parallel_for(s0, s1, [&](std::size_t l) {
      built[l] = rasteriseLeaf(keyOrigin(pairs[starts[l]].first), pairs.data() + starts[l],
                               pairs.data() + starts[l + 1], index.caps, o.voxelSize, background);
    });
    if (progress && !progress(kRasterShare * (slice + 1) / kProgressSlices)) {
      for (LeafT* leaf : built) delete leaf;
      return nullptr;
    }
  }
  auto grid = openvdb::FloatGrid::create(background);
  openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(o.voxelSize);
  xf->postTranslate(openvdb::Vec3d(o.gridOffset.x(), o.gridOffset.y(), o.gridOffset.z()) * o.voxelSize);
  grid->setTransform(xf);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  for (LeafT* leaf : built)
    if (leaf) grid->tree().addLeaf(leaf);  // the tree takes ownership
  return grid;
}

/** The nearest capsule surface to index-space point x: signed distance and unit direction
 *  away from it. `crease` is set when another capsule's surface is almost as near but faces
 *  another way: x is where two tubes meet, and the nearest surface there may lie inside the
 *  other tube. */
struct Nearest {
  double distance = INFINITY;
  Vector3d direction = Vector3d::Zero();
  bool crease = false;
};

Nearest nearestSurface(const LeafIndex& index, const Vector3d& x) {
  const auto [b, e] = index.near(x);
  auto surfaceAt = [&](std::size_t i, Vector3d& direction) {
    const IndexCapsule& c = index.caps[static_cast<std::size_t>(index.pairs[i].second)];
    const double t = c.len2 > 0 ? std::clamp((x - c.a).dot(c.ab) / c.len2, 0.0, 1.0) : 0.0;
    const Vector3d off = x - (c.a + t * c.ab);
    const double n = off.norm();
    direction = n > 0 ? Vector3d(off / n) : Vector3d::Zero();
    return n > 0 ? n - c.radius : INFINITY;
  };
  Nearest out;
  Vector3d dir;
  for (std::size_t i = b; i < e; ++i)
    if (const double d = surfaceAt(i, dir); d < out.distance) out.distance = d, out.direction = dir;
  for (std::size_t i = b; i < e && !out.crease; ++i)
    out.crease = surfaceAt(i, dir) < out.distance + kCreaseBandVoxels && dir.dot(out.direction) < kCreaseCosine;
  return out;
}

/** Per vertex: whether another vertex lies in the same grid cell. The mesher puts two vertices
 *  in a cell that two sheets of surface cross (a gap or a neck thinner than a voxel); projected
 *  onto the same tube they would land on each other and their faces would cross. */
std::vector<bool> sharesItsCell(const SolidMesh& m, const VoxelMeshOptions& o) {
  std::vector<std::pair<std::uint64_t, std::size_t>> cells(m.vertices.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    const Eigen::Vector3i c = (m.vertices[v] / o.voxelSize - o.gridOffset).array().floor().cast<int>();
    cells[v] = {leafKey(c.x(), c.y(), c.z()), v};
  }
  std::sort(cells.begin(), cells.end());
  std::vector<bool> shared(m.vertices.size(), false);
  for (std::size_t i = 1; i < cells.size(); ++i)
    if (cells[i].first == cells[i - 1].first) shared[cells[i].second] = shared[cells[i - 1].second] = true;
  return shared;
}

/** Moves each vertex that shares its cell a part of the way toward the centroid of its
 *  neighbours. The mesher can put a cell's two vertices (one per sheet) at the same point, as
 *  it did where two tubes of a packed sphere came within a voxel of each other; the faces
 *  around them then meet at that point and the solid fails its self-intersection check on
 *  every lattice. Each vertex's neighbours lie on its own sheet, so the move takes the two
 *  apart. */
void separateSheets(SolidMesh& m, const std::vector<bool>& shared) {
  std::vector<Vector3d> sum(m.vertices.size(), Vector3d::Zero());
  std::vector<int> count(m.vertices.size(), 0);
  for (const Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(t[k]);
      if (!shared[v]) continue;
      sum[v] += m.vertices[static_cast<std::size_t>(t[(k + 1) % 3])] + m.vertices[static_cast<std::size_t>(t[(k + 2) % 3])];
      count[v] += 2;
    }
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (count[v] > 0) m.vertices[v] += kSheetSeparation * (sum[v] / count[v] - m.vertices[v]);
}

/** Moves each vertex onto the exact union of capsules (a few Newton steps on its distance).
 *  The contour's vertices average the crossings of a cell's edges, which lies inside a convex
 *  surface: at r / 5 voxels a tube came out 0.75% thin (1.5% of the torus volume), after the
 *  projection the flat triangles' sag is what remains (under 0.5%). Vertices where tubes meet
 *  (creases) stay where the contour put them: moved onto one tube they could end up inside the
 *  other, and the surface would cross itself. So do vertices farther than a fraction of a voxel
 *  from the surface (a bridge across a gap finer than the grid), and vertices that share their
 *  cell with another. */
void projectOntoCapsules(SolidMesh& m, const LeafIndex& index, const VoxelMeshOptions& o,
                         const std::vector<bool>& shared) {
  tbb::parallel_for(std::size_t{0}, m.vertices.size(), [&](std::size_t v) {
    if (shared[v]) return;
    Vector3d x = m.vertices[v] / o.voxelSize - o.gridOffset;  // index space
    for (int step = 0; step < kProjectionSteps; ++step) {
      const Nearest n = nearestSurface(index, x);
      if (n.crease || !(std::abs(n.distance) <= kMaxProjectionVoxels)) return;
      x -= n.distance * n.direction;
    }
    m.vertices[v] = (x + o.gridOffset) * o.voxelSize;
  });
}

SolidMesh contour(const openvdb::FloatGrid& grid, double adaptivity) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, tris, quads, 0.0, adaptivity);
  SolidMesh m;
  m.vertices.reserve(points.size());
  for (const auto& p : points) m.vertices.emplace_back(p.x(), p.y(), p.z());
  m.triangles.reserve(tris.size() + 2 * quads.size());
  for (const auto& t : tris) m.triangles.emplace_back(t[0], t[1], t[2]);
  for (const auto& q : quads) {
    // Split along the shorter diagonal: the better-shaped pair of triangles.
    const auto& v = m.vertices;
    if ((v[q[0]] - v[q[2]]).squaredNorm() <= (v[q[1]] - v[q[3]]).squaredNorm()) {
      m.triangles.emplace_back(q[0], q[1], q[2]);
      m.triangles.emplace_back(q[0], q[2], q[3]);
    } else {
      m.triangles.emplace_back(q[0], q[1], q[3]);
      m.triangles.emplace_back(q[1], q[2], q[3]);
    }
  }
  if (signedVolume(m) < 0)  // OpenVDB's winding depends on the sign convention: make it outward
    for (Eigen::Vector3i& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

void checkOptions(const std::vector<Capsule>& capsules, const VoxelMeshOptions& o) {
  if (!(std::isfinite(o.voxelSize) && o.voxelSize > 0)) throw InputError("the voxel size must be positive");
  if (!(o.adaptivity >= 0 && o.adaptivity <= 1)) throw InputError("the adaptivity must lie in [0, 1]");
  if (capsules.empty()) throw InputError("there is nothing to mesh (no curves)");
  if (o.threads < 0) throw InputError("the thread count must not be negative");
}

}  // namespace

MeshingEstimate estimateMeshing(const std::vector<Capsule>& capsules, double voxelSize) {
  MeshingEstimate e;
  if (!(voxelSize > 0)) return e;
  for (const Capsule& c : capsules) {
    const double reach = c.radius / voxelSize + kHalfBandVoxels;
    const double length = (c.b - c.a).norm() / voxelSize;
    // A chain's capsules share their end balls: count a ball only for a lone one.
    e.voxels += M_PI * reach * reach * length + (length == 0 ? 4.0 / 3.0 * M_PI * reach * reach * reach : 0.0);
    e.triangles += kTrianglesPerSurfaceVoxel * 2 * M_PI * (c.radius / voxelSize) * length;
  }
  e.bytes = kBytesPerBandVoxel * e.voxels + kBytesPerTriangle * e.triangles;
  return e;
}

std::optional<SolidMesh> meshCapsuleUnion(const std::vector<Capsule>& capsules, const VoxelMeshOptions& options,
                                          const std::function<bool(double)>& progress) {
  checkOptions(capsules, options);
  openvdb::initialize();
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  std::optional<SolidMesh> out;
  arena.execute([&] {
    const LeafIndex index = indexLeaves(capsules, options);
    openvdb::FloatGrid::Ptr grid = rasterise(index, options, progress);
    if (!grid) return;
    out = contour(*grid, options.adaptivity);
    grid.reset();
    const std::vector<bool> shared = sharesItsCell(*out, options);
    separateSheets(*out, shared);
    if (options.projectToSurface) projectOntoCapsules(*out, index, options, shared);
  });
  if (out && progress && !progress(1.0)) out.reset();
  return out;
}

}  // namespace cw::core
