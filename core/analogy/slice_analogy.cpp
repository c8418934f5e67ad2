#include "core/analogy/slice_analogy.h"

#include "core/analogy/slice_deformation.h"
#include "core/mesh/loop_refine.h"
#include "core/mesh/mesh_validation.h"
#include "core/solver/work_pool.h"
#include "core/util/input_error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace cw::core {
namespace {

constexpr int kMaxLevel = 4;
/** Without a length, the example spans this share of the mesh's bounding-box diagonal. */
constexpr double kDefaultExampleShare = 0.25;
/** Without a spacing, samples lie this share of the example's length apart. */
constexpr double kDefaultSpacingShare = 0.01;
/** A silhouette's default radius of influence, as a share of the bounding-box diagonal. */
constexpr double kSilhouetteRadiusShare = 0.05;
/** The default radius of influence as a share of the family's plane spacing: each slice then
 *  governs its own band, and neighbouring slices' features blur less into each other. */
constexpr double kRadiusShareOfSpacing = 0.5;
/** The run across a closed slice's seam reaches this many sample spacings either side (at most
 *  this share of the loop); the blend into it, half as far. */
constexpr double kSeamReachSpacings = 40;
constexpr double kSeamShareOfLoop = 0.45;
/** Slices filtered between two progress reports, per thread. */
constexpr int kSlicesPerReport = 4;

double diagonalOf(const ControlMesh& mesh) {
  return (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
}

Polyline2 scaled(const Polyline2& p, double factor) {
  Polyline2 out;
  for (const Eigen::Vector2d& x : p) out.push_back(factor * x);
  return out;
}

double exampleLength(const ControlMesh& mesh, const SliceAnalogyOptions& o) {
  return o.exampleLength > 0 ? o.exampleLength : kDefaultExampleShare * diagonalOf(mesh);
}

double familyRadius(const ControlMesh& mesh, const SliceFamily& f, double forced) {
  if (forced > 0) return forced;
  if (f.kind == SliceFamilyKind::Silhouette) return kSilhouetteRadiusShare * diagonalOf(mesh);
  const Eigen::Vector3d d = f.direction.normalized();
  if (f.kind == SliceFamilyKind::Parallel) {
    const Eigen::VectorXd along = mesh.vertices * d;
    return kRadiusShareOfSpacing * (f.spacing > 0 ? f.spacing : (along.maxCoeff() - along.minCoeff()) / f.count);
  }
  const Eigen::Vector3d c = f.centre.allFinite() ? f.centre : Eigen::Vector3d(0.5 * (mesh.vertices.colwise().maxCoeff() + mesh.vertices.colwise().minCoeff()).transpose());
  double mean = 0;
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    const Eigen::Vector3d r = mesh.vertices.row(v).transpose() - c;
    mean += (r - r.dot(d) * d).norm() / mesh.vertexCount();
  }
  return kRadiusShareOfSpacing * std::numbers::pi * mean / f.count;
}

/** A slice drawn in its plane: points (a closed slice's first repeated at its end), its surface
 *  normals there, and the arc length at each. */
struct Planar {
  Polyline2 points, normals;
  std::vector<double> s;
  std::vector<Eigen::Vector3d> positions;
};

Planar planarOf(const Slice& slice, const std::vector<Eigen::Vector3d>& vertexNormals) {
  Planar p;
  const std::size_t m = slice.samples.size();
  for (std::size_t k = 0; k <= (slice.closed ? m : m - 1); ++k) {
    const SliceSample& x = slice.samples[k % m];
    const Eigen::Vector3d r = x.position - slice.origin, n = sampleNormal(vertexNormals, x);
    p.points.emplace_back(r.dot(slice.e1), r.dot(slice.e2));
    p.normals.emplace_back(n.dot(slice.e1), n.dot(slice.e2));
    p.positions.push_back(x.position);
    p.s.push_back(k == 0 ? 0.0 : p.s.back() + (p.points[k] - p.points[k - 1]).norm());
  }
  return p;
}

/** Linear interpolation of per-sample values at arc length `at` (values sampled at `s`). */
template <class V>
V atLength(const std::vector<double>& s, const std::vector<V>& values, double at) {
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), at) - s.begin());
  if (k == 0) return values.front();
  if (k >= s.size()) return values.back();
  const double len = s[k] - s[k - 1], f = len > 0 ? (at - s[k - 1]) / len : 0.0;
  return (1 - f) * values[k - 1] + f * values[k];
}

/** B' - B of an analogy's samples, in space (the slice's plane). */
std::vector<Eigen::Vector3d> offsetsOf(const Slice& slice, const AnalogyResult& r) {
  std::vector<Eigen::Vector3d> d;
  for (std::size_t i = 0; i < r.target.size(); ++i) {
    const Eigen::Vector2d off = r.filtered[i] - r.target[i];
    d.push_back(off.x() * slice.e1 + off.y() * slice.e2);
  }
  return d;
}

/** Arc lengths of an analogy's samples, spread evenly over `length` (it resamples so). */
std::vector<double> evenly(double length, std::size_t count) {
  std::vector<double> s;
  for (std::size_t i = 0; i < count; ++i) s.push_back(length * static_cast<double>(i) / static_cast<double>(count - 1));
  return s;
}

/** A closed slice is filtered as an open curve from its first sample round to it again, so B'
 *  would jump at that seam. A second, short analogy runs across the seam (from `reach` before
 *  it to `reach` after), and near the seam the displacements blend into its own, wholly at the
 *  seam itself: the filtered slice closes, and convex blends keep bumps on their side. */
void closeSeam(const Slice& slice, const Planar& p, const Polyline2& a, const Polyline2& aPrime, const AnalogyOptions& o,
               std::vector<Eigen::Vector3d>& d) {
  const double length = p.s.back(), reach = std::min(kSeamShareOfLoop * length, kSeamReachSpacings * o.spacing);
  Planar run;  // the loop's points from length - reach round to reach
  for (std::size_t k = 0; k + 1 < p.points.size(); ++k)
    if (p.s[k] >= length - reach) run.points.push_back(p.points[k]), run.normals.push_back(p.normals[k]);
  const double seamAt = length - p.s[p.points.size() - 1 - run.points.size()];  // the seam's arc length along the run
  for (std::size_t k = 0; k < p.points.size() && p.s[k] <= reach; ++k) run.points.push_back(p.points[k]), run.normals.push_back(p.normals[k]);
  if (std::lround((seamAt + reach) / o.spacing) + 1 < 2 * o.halfWidth + 1) return;  // a loop too short for a second run
  AnalogyOptions across = o;
  across.targetNormals = run.normals;
  const AnalogyResult r = applyCurveAnalogy(a, aPrime, run.points, across);
  const std::vector<Eigen::Vector3d> seam = offsetsOf(slice, r);
  const std::vector<double> sSeam = evenly(polylineLength(r.target), seam.size()), s = evenly(length, d.size());
  const double blend = 0.5 * reach;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double t = s[i] <= 0.5 * length ? s[i] : s[i] - length;  // signed distance from the seam
    if (std::abs(t) >= blend) continue;
    const double toSeam = 0.5 * (1 + std::cos(std::numbers::pi * t / blend));
    d[i] = (1 - toSeam) * d[i] + toSeam * atLength(sSeam, seam, seamAt + t);
  }
}

/** The slice's displacements and its curves before and after, from B' - B at the analogy's samples. */
void carryBack(const Slice& slice, const Planar& p, const std::vector<Eigen::Vector3d>& d, SliceDisplacement& move,
               SliceCurve& curve) {
  const std::vector<double> sr = evenly(p.s.back(), d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    curve.before.push_back(atLength(p.s, p.positions, sr[i]));
    curve.after.push_back(curve.before.back() + d[i]);
  }
  for (std::size_t k = 0; k < slice.samples.size(); ++k) move.displacement.push_back(atLength(sr, d, p.s[k]));
  curve.closed = slice.closed;
  curve.family = slice.family;
}

struct Filtered {
  bool used = false;
  SliceDisplacement move;
  SliceCurve curve;
};

Filtered filterSlice(const Slice& slice, const std::vector<Eigen::Vector3d>& normals, const Polyline2& a,
                     const Polyline2& aPrime, const AnalogyOptions& o, double radius) {
  Filtered f;
  const Planar p = planarOf(slice, normals);
  if (std::lround(p.s.back() / o.spacing) + 1 < 2 * o.halfWidth + 1) return f;  // too short to have a neighbourhood
  AnalogyOptions withNormals = o;
  withNormals.targetNormals = p.normals;
  const AnalogyResult r = applyCurveAnalogy(a, aPrime, p.points, withNormals);
  f.used = true;
  f.move.radius = radius;
  std::vector<Eigen::Vector3d> d = offsetsOf(slice, r);
  if (slice.closed) closeSeam(slice, p, a, aPrime, o, d);
  carryBack(slice, p, d, f.move, f.curve);
  return f;
}

/** Every slice filtered, a few per thread between progress reports. False when cancelled. */
bool filterAll(const std::vector<Slice>& slices, const std::vector<Eigen::Vector3d>& normals, const Polyline2& a,
               const Polyline2& aPrime, const AnalogyOptions& o, const std::vector<double>& radii, int threads,
               const std::function<bool(double)>& progress, std::vector<Filtered>& out) {
  out.assign(slices.size(), {});
  WorkPool pool(std::max(1, threads));
  const int chunk = kSlicesPerReport * std::max(1, threads), total = static_cast<int>(slices.size());
  for (int first = 0; first < total; first += chunk) {
    const int count = std::min(chunk, total - first);
    pool.run(count, [&](int i) {
      const std::size_t c = static_cast<std::size_t>(first + i);
      out[c] = filterSlice(slices[c], normals, a, aPrime, o, radii[static_cast<std::size_t>(slices[c].family)]);
    });
    if (progress && !progress(0.1 + 0.7 * (first + count) / std::max(1, total))) return false;
  }
  return true;
}

SliceAnalogyResult cancelledResult() {
  SliceAnalogyResult r;
  r.cancelled = true;
  return r;
}

}  // namespace

std::vector<char> refineRegion(const ControlMesh& mesh, const std::vector<char>& region, int levels) {
  if (region.empty()) return {};
  ControlMesh indicator = mesh;
  indicator.vertices.setZero();
  for (int v = 0; v < mesh.vertexCount(); ++v) indicator.vertices(v, 0) = region[static_cast<std::size_t>(v)] ? 1.0 : 0.0;
  const ControlMesh refined = loopRefine(indicator, levels);  // Loop's rules use the connectivity only
  std::vector<char> out(static_cast<std::size_t>(refined.vertexCount()));
  for (int v = 0; v < refined.vertexCount(); ++v) out[static_cast<std::size_t>(v)] = refined.vertices(v, 0) >= 0.5;
  return out;
}

void checkSliceAnalogy(const ControlMesh& mesh, const Polyline2& a, const Polyline2& aPrime, const SliceAnalogyOptions& o) {
  if (mesh.empty()) throw InputError("there is no mesh to slice");
  if (o.families.empty()) throw InputError("no slice family given: add parallel or rotating planes");
  if (o.level < 0 || o.level > kMaxLevel) throw InputError("the refinement level must be 0 to " + std::to_string(kMaxLevel));
  if (!(o.radius >= 0) || !std::isfinite(o.radius)) throw InputError("the radius of influence must be a positive number");
  for (const SliceFamily& f : o.families)
    if (f.kind != SliceFamilyKind::Silhouette) slicePlanes(mesh, f);  // throws for a bad count or direction
  if (!(o.exampleLength >= 0) || !std::isfinite(o.exampleLength)) throw InputError("the example length must be a positive number");
  if (!(o.analogy.spacing >= 0) || !std::isfinite(o.analogy.spacing))
    throw InputError("the sample spacing must be a positive number (or 0 for the default)");
  if (!o.region.empty() && o.region.size() != static_cast<std::size_t>(mesh.vertexCount()))
    throw InputError("the region has " + std::to_string(o.region.size()) + " vertex flags for a mesh of " +
                     std::to_string(mesh.vertexCount()) + " vertices");
  if (!o.region.empty() && std::none_of(o.region.begin(), o.region.end(), [](char c) { return c != 0; }))
    throw InputError("the region is empty: paint where the surface may change");
  if (a.size() != aPrime.size())
    throw InputError("A and A' must have the same number of points (" + std::to_string(a.size()) + " and " +
                     std::to_string(aPrime.size()) + "): A' is A changed point for point");
  for (const Polyline2* p : {&a, &aPrime})
    for (const Eigen::Vector2d& x : *p)
      if (!x.allFinite()) throw InputError(std::string("the example curve ") + (p == &a ? "A" : "A'") + " has a point that is not finite");
  if (a.size() < 2 || !(polylineLength(a) > 0)) throw InputError("the example curve A has no length");
}

SliceAnalogyResult applySliceAnalogy(const ControlMesh& mesh, const Polyline2& a, const Polyline2& aPrime,
                                     const SliceAnalogyOptions& o, const std::function<bool(double)>& progress) {
  checkSliceAnalogy(mesh, a, aPrime, o);
  SliceAnalogyResult result;
  auto last = std::chrono::steady_clock::now();
  const auto lap = [&last] {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last).count();
    last = now;
    return s;
  };
  result.refined = loopRefine(mesh, o.level);
  const std::vector<char> region = refineRegion(mesh, o.region, o.level);
  result.refineSeconds = lap();
  const std::vector<Slice> slices = sliceMesh(result.refined, o.families, region);
  result.slices = static_cast<int>(slices.size());
  result.sliceSeconds = lap();
  if (progress && !progress(0.1)) return cancelledResult();
  const double length = exampleLength(mesh, o), factor = length / polylineLength(a);
  AnalogyOptions analogy = o.analogy;
  if (analogy.spacing <= 0) analogy.spacing = kDefaultSpacingShare * length;
  if (const long samples = std::lround(length / analogy.spacing) + 1; samples < 2 * analogy.halfWidth + 1)
    throw InputError("at spacing " + std::to_string(analogy.spacing) + " the example A has " + std::to_string(samples) +
                     " samples; it needs at least " + std::to_string(2 * analogy.halfWidth + 1) + " (2w + 1)");
  std::vector<double> radii;
  for (const SliceFamily& f : o.families) radii.push_back(familyRadius(result.refined, f, o.radius));
  const std::vector<Eigen::Vector3d> normals = vertexNormals(result.refined);
  std::vector<Filtered> filtered;
  if (!filterAll(slices, normals, scaled(a, factor), scaled(aPrime, factor), analogy, radii, o.threads, progress, filtered))
    return cancelledResult();
  result.filterSeconds = lap();
  std::vector<Slice> used;
  std::vector<SliceDisplacement> moves;
  for (std::size_t c = 0; c < slices.size(); ++c) {
    if (!filtered[c].used) { ++result.skipped; continue; }
    used.push_back(slices[c]);
    moves.push_back(std::move(filtered[c].move));
    result.curves.push_back(std::move(filtered[c].curve));
  }
  if (used.empty())
    throw InputError("every slice is shorter than 2w + 1 samples at spacing " + std::to_string(analogy.spacing) +
                     ": use a smaller spacing or a larger region");
  DeformationReport report;
  result.deformed = result.refined;
  result.deformed.vertices = deformBySlices(result.refined, used, moves, region, o.threads, &report);
  result.moved = report.moved;
  result.largestMove = report.largestMove;
  try {
    validateControlMesh(result.deformed);
  } catch (const InputError& e) {
    throw InputError(std::string("the reshaped mesh is not valid (") + e.what() + "): try a smaller example or radius");
  }
  result.deformSeconds = lap();
  if (progress) progress(1.0);
  return result;
}

}  // namespace cw::core
