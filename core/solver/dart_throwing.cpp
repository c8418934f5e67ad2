#include "core/solver/dart_throwing.h"

#include "core/util/input_error.h"
#include "core/util/random.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

namespace cw::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/** Misses in a row that mean the surface is full, at least, and per point placed. */
constexpr int kMinMissesWhenFull = 2000;
constexpr int kMissesPerPoint = 20;

/** Running sums of the triangles' 3D areas, for drawing a triangle by its area. */
std::vector<double> cumulativeAreas(const LimitTessellation& t) {
  std::vector<double> sum(t.triangles.rows());
  double total = 0;
  for (Eigen::Index f = 0; f < t.triangles.rows(); ++f) {
    const Eigen::Vector3d a = t.positions.row(t.triangles(f, 0)), b = t.positions.row(t.triangles(f, 1)),
                          c = t.positions.row(t.triangles(f, 2));
    total += 0.5 * (b - a).cross(c - a).norm();
    sum[f] = total;
  }
  return sum;
}

/** The per-vertex clearance the candidates are tested against, and how it is lowered. */
class Clearance {
public:
  explicit Clearance(const GeodesicDistance& g) : g_(g), m_(g.tessellation().positions.rows(), kInf) {}

  /** Lowers the clearance to (distance from `sources`) - `offset`. */
  void absorb(std::span<const SurfacePoint> sources, double offset) {
    const auto d = g_.vertexDistances(sources);
    for (std::size_t v = 0; v < m_.size(); ++v)
      if (std::isfinite((*d)[v])) m_[v] = std::min(m_[v], (*d)[v] - offset);
  }

  double at(int triangle, const Eigen::Vector3d& bary) const {
    const auto& t = g_.tessellation().triangles;
    double v = 0;
    for (int k = 0; k < 3; ++k) {
      const double mk = m_[t(triangle, k)];
      if (!std::isfinite(mk)) return kInf;  // no source reaches this corner: nothing is near
      v += bary[k] * mk;
    }
    return v;
  }

private:
  const GeodesicDistance& g_;
  std::vector<double> m_;
};

}  // namespace

std::vector<int> boundaryVertices(const LimitTessellation& t) {
  std::unordered_map<std::uint64_t, int> uses;
  auto key = [](int a, int b) { return (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b)); };
  for (Eigen::Index f = 0; f < t.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++uses[key(t.triangles(f, k), t.triangles(f, (k + 1) % 3))];
  std::vector<char> on(t.positions.rows(), 0);
  for (const auto& [k, n] : uses)
    if (n == 1) on[k >> 32] = on[k & 0xffffffffu] = 1;
  std::vector<int> out;
  for (std::size_t v = 0; v < on.size(); ++v)
    if (on[v]) out.push_back(int(v));
  return out;
}

DartThrowingResult throwDarts(const GeodesicDistance& geodesics, const std::function<double(const SurfacePoint&)>& sizeAt,
                              std::span<const SurfacePoint> keepOut, const DartThrowingOptions& o,
                              const std::function<bool(int placed)>& placed) {
  if (o.count < 0) throw InputError("dart throwing: the count cannot be negative");
  if (o.maxMisses < 0) throw InputError("dart throwing: the number of misses cannot be negative");
  const LimitTessellation& t = geodesics.tessellation();
  const std::vector<double> area = cumulativeAreas(t);
  if (area.empty() || !(area.back() > 0)) throw InputError("dart throwing: the surface has no area");

  Clearance clearance(geodesics);
  std::vector<SurfacePoint> walls(keepOut.begin(), keepOut.end());
  for (int v : boundaryVertices(t)) walls.push_back(t.params[v]);
  if (!walls.empty()) clearance.absorb(walls, 0.0);

  SeededRandom random(o.seed);
  DartThrowingResult r;
  int misses = 0;
  for (;;) {
    if (o.count > 0 && int(r.points.size()) >= o.count) break;
    const int allowed = o.maxMisses > 0 ? o.maxMisses
                                        : std::max(kMinMissesWhenFull, kMissesPerPoint * int(r.points.size()));
    if (misses >= allowed) {
      r.full = true;
      break;
    }
    ++r.attempts;
    const double pick = random.uniform() * area.back();
    const int f = int(std::upper_bound(area.begin(), area.end(), pick) - area.begin());
    const int triangle = std::min(f, int(area.size()) - 1);
    // Uniform in the triangle: the square-root warp of two uniform numbers.
    const double s = std::sqrt(random.uniform()), w = random.uniform();
    const Eigen::Vector3d bary(1 - s, s * (1 - w), s * w);
    const SurfacePoint p = t.pointIn(triangle, bary);
    const double size = sizeAt(p);
    if (!(std::isfinite(size) && size > 0))
      throw InputError("dart throwing: the size at a point of face " + std::to_string(p.face) + " is not positive");
    if (clearance.at(triangle, bary) < 0.5 * size) {
      ++misses;
      continue;
    }
    misses = 0;
    r.points.push_back(p);
    r.sizes.push_back(size);
    const SurfacePoint one[] = {p};
    clearance.absorb(one, 0.5 * size);
    if (placed && !placed(int(r.points.size()))) {
      r.cancelled = true;
      break;
    }
  }
  return r;
}

}  // namespace cw::core
