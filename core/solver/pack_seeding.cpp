// The start of a packing: where the curves go (dart throwing or farthest-point sampling), which
// kind each is, how it is turned, and how small it starts so that it is clear of every other.
#include "core/solver/curve_placement.h"
#include "core/solver/dart_throwing.h"
#include "core/solver/energies/segment_distance.h"
#include "core/solver/network_queries.h"
#include "core/solver/pack_sphere.h"
#include "core/solver/pack_surface_internals.h"
#include "core/util/input_error.h"
#include "core/util/random.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cw::core::pack {
namespace {

/** A curve whose target size is below this many rod radii is mostly rod: it does not fit. */
constexpr double kMinTargetInRods = 3.0;
/** A start curve too close to another curve is halved at most this many times. */
constexpr int kMaxShrinks = 6;
/** A start curve whose edges, laid on the surface, are longer or shorter than their scaled
 *  rest length by more than this fraction is too large for the surface's curvature there. */
constexpr double kMaxStartStrain = 0.2;
/** Salt of the random angles' generator, so they do not repeat the darts' numbers. */
constexpr std::uint64_t kAngleSalt = 0xa11e5ull;

// Smallest 3D distance between the edges of two closed polylines (+inf when their bounding
// spheres are more than `reach` apart).
double polylineDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double reach) {
  auto sphere = [](const std::vector<Eigen::Vector3d>& x) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : x) c += p;
    c /= double(x.size());
    double r = 0;
    for (const auto& p : x) r = std::max(r, (p - c).norm());
    return std::pair{c, r};
  };
  const auto [ca, ra] = sphere(a);
  const auto [cb, rb] = sphere(b);
  if ((ca - cb).norm() > ra + rb + reach) return kInf;
  double best = kInf;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      best = std::min(best, energy::segmentDistanceSquared(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()],
                                                           nullptr));
  return std::sqrt(best);
}

/** The share-weighted mean flat area of the shapes at scale 1. */
double meanShapeArea(const std::vector<PackShape>& shapes) {
  double a = 0, w = 0;
  for (const PackShape& s : shapes) a += s.weight * s.area(), w += s.weight;
  return a / w;
}

/** Where the curves go and the size each was seeded at. */
struct Seeds {
  std::vector<SurfacePoint> centres;
  std::vector<double> sizes;
  int attempts = 0;
};

void checkSizes(const PackSurfaceOptions& o, double uniform, double rodRadius) {
  const double least = kMinTargetInRods * rodRadius;
  if (o.sizing.empty()) {
    if (uniform < least)
      throw InputError("too many curves to fit: " + std::to_string(o.curves) + " curves at coverage " + num(o.coverage) +
                       " would have a radius of " + num(uniform / rodRadius) + " rod radii, less than " +
                       num(kMinTargetInRods) + "; use fewer curves, a higher coverage or a thinner rod");
    return;
  }
  for (std::size_t v = 0; v < o.sizing.size(); ++v)
    if (o.sizing[v] < least)
      throw InputError("the size at vertex " + std::to_string(v) + " is " + num(o.sizing[v] / rodRadius) +
                       " rod radii, less than " + num(kMinTargetInRods) + ": a curve there would be mostly rod");
}

/** Share of a seeding's progress that the darts take (the rest: the sampling set-up before, the
 *  placement after). */
constexpr double kDartShare = 0.8;
/** Random sequential adsorption fills about this share of the plane with disks before no more
 *  fit: how many darts a full surface takes, for the progress of a density. */
constexpr double kSaturationDensity = 0.55;

std::optional<Seeds> seed(const LimitSurface& surface, const PackSurfaceOptions& o, double uniform,
                          const std::vector<SurfacePoint>& keepOutPoints, double area,
                          const PackProgressFraction& progress) {
  std::optional<SizingSampler> field;
  if (!o.sizing.empty()) field.emplace(surface, o.sizing);
  const auto sizeAt = [&](const SurfacePoint& p) { return field ? field->at(p) : uniform; };
  const double smallest = o.sizing.empty() ? uniform : *std::min_element(o.sizing.begin(), o.sizing.end());
  // The sampling resolves the sizes asked for (with a field, as many curves as its smallest
  // size would give), not a count that may not fit.
  const int expected = o.sizing.empty() ? o.curves : int(std::min(1e5, area / (M_PI * smallest * smallest)));
  const GeodesicDistance geodesics(surface, o.sampleLevel < 0 ? packSampleLevel(surface, expected) : o.sampleLevel);
  Seeds s;
  if (o.seeding == PackSeeding::FarthestPoint) {
    if (o.curves > geodesics.tessellation().triangles.rows() / 4)
      throw InputError("too many curves to fit: " + std::to_string(o.curves) + " curves for a sampling of " +
                       std::to_string(geodesics.tessellation().triangles.rows()) + " triangles");
    s.centres = farthestPointSamples(geodesics, o.curves);
    for (const SurfacePoint& c : s.centres) s.sizes.push_back(sizeAt(c));
    return s;
  }
  DartThrowingOptions d;
  d.count = o.density > 0 ? 0 : o.curves;
  d.seed = o.seed;
  double meanSize = uniform;
  if (!o.sizing.empty()) meanSize = std::accumulate(o.sizing.begin(), o.sizing.end(), 0.0) / double(o.sizing.size());
  const double full = std::max(1.0, kSaturationDensity * area / (M_PI * 0.25 * meanSize * meanSize));
  const double target = d.count > 0 ? double(d.count) : full;
  const auto placed = [&](int n) { return !progress || progress((1 - kDartShare) + kDartShare * std::min(1.0, n / target)); };
  if (progress && !progress(1 - kDartShare)) return std::nullopt;
  DartThrowingResult r = throwDarts(geodesics, sizeAt, keepOutPoints, d, placed);
  if (r.cancelled) return std::nullopt;
  const int fit = int(r.points.size());
  if (o.density > 0) {
    const int wanted = std::max(1, int(std::lround(o.density * fit)));
    r.points.resize(std::min(wanted, fit));  // dart throwing is sequential: a prefix is a sparser run
    r.sizes.resize(r.points.size());
  } else if (fit < o.curves) {
    throw InputError("too many curves to fit: the surface holds about " + std::to_string(fit) + " curves at " +
                     (o.sizing.empty() ? "this size" : "the painted sizes") + ", not " + std::to_string(o.curves) +
                     "; ask for at most " + std::to_string(fit) + ", or paint smaller sizes");
  }
  if (r.points.empty()) throw InputError("no curve fits on the surface at the painted sizes");
  s.centres = std::move(r.points);
  s.sizes = std::move(r.sizes);
  s.attempts = r.attempts;
  return s;
}

/** Lays packed curves at their centres, halving any that crosses the boundary, folds over the
 *  surface or comes within d_max of another curve or a keep-out. */
class Placer {
public:
  Placer(const LimitSurface& surface, const PackSurfaceOptions& o, const std::vector<PackShape>& shapes,
         const Seeds& seeds, const std::vector<int>& shapeOf, const std::vector<std::vector<Eigen::Vector3d>>& kept)
      : surface_(surface), embedding_(surface), o_(o), shapes_(shapes), seeds_(seeds), shapeOf_(shapeOf), kept_(kept),
        curves_(seeds.centres.size()), x_(seeds.centres.size()), angle_(seeds.centres.size()) {
    SeededRandom random(o.seed ^ kAngleSalt);
    for (double& a : angle_) a = 2 * M_PI * random.uniform();
  }

  /** Places every curve, starting from `startScale`; the number of curves that had to start
   *  smaller. */
  int placeAll(const std::vector<double>& startScale, double clearance) {
    const int n = int(curves_.size());
    std::vector<int> shrinks(n, -1);
    std::vector<char> redo(n, 1);
    for (;;) {
      for (int i = 0; i < n; ++i) {
        if (!redo[i]) continue;
        do {
          if (++shrinks[i] > kMaxShrinks)
            throw InputError("curve " + std::to_string(i) + " cannot be started on the surface: at 1/" +
                             std::to_string(1 << kMaxShrinks) + " of the start size it still crosses the boundary, " +
                             "folds over the surface or touches a kept curve");
        } while (!place(i, startScale[i] * std::pow(0.5, shrinks[i]), clearance));
        redo[i] = 0;
      }
      if (!separate(shrinks, redo, clearance)) break;
    }
    return int(std::count_if(shrinks.begin(), shrinks.end(), [](int s) { return s > 0; }));
  }

  std::vector<EmbeddedCurve>& curves() { return curves_; }

private:
  /** Lays curve i at `scale`; false when that crosses the boundary, the surface's curvature
   *  distorts it (an edge off its scaled rest length by more than kMaxStartStrain: the
   *  projection folded it over a ridge) or it comes within `clearance` of a keep-out. */
  bool place(int i, double scale, double clearance) {
    const SurfacePoint& centre = seeds_.centres[i];
    const Eigen::Vector3d dir = packDirection(surface_, centre, o_.orientation, o_.fixedDirection, angle_[i]);
    EmbeddedCurve c;
    try {
      c = makeEmbeddedCurve(embedding_, centre, dir, shapes_[shapeOf_[i]].polygon, true, scale);
    } catch (const InputError&) {
      return false;
    }
    std::vector<Eigen::Vector3d> p;
    for (const SurfacePoint& q : c.points) p.push_back(surface_.position(q));
    for (int e = 0; e < c.rest.edgeCount(); ++e) {
      const double strain = (p[c.rest.edgeEnd(e)] - p[e]).norm() / (scale * c.rest.edgeLengths[e]) - 1;
      if (!(std::abs(strain) <= kMaxStartStrain)) return false;
    }
    for (const auto& k : kept_)
      if (polylineDistance(p, k, clearance) <= clearance) return false;
    curves_[i] = std::move(c);
    x_[i] = std::move(p);
    return true;
  }

  /** Marks both curves of every pair within `clearance` for a smaller start; whether any was. */
  bool separate(const std::vector<int>& shrinks, std::vector<char>& redo, double clearance) const {
    bool clash = false;
    for (std::size_t i = 0; i < curves_.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) {
        if (polylineDistance(x_[i], x_[j], clearance) > clearance) continue;
        if (shrinks[i] >= kMaxShrinks && shrinks[j] >= kMaxShrinks)
          throw InputError("too many curves to fit: curves " + std::to_string(j) + " and " + std::to_string(i) +
                           " cannot be started apart (they stay within d_max = " + num(clearance) +
                           " of each other at 1/" + std::to_string(1 << kMaxShrinks) +
                           " of the start size); use fewer curves or a thinner rod");
        redo[i] = shrinks[i] < kMaxShrinks;
        redo[j] = shrinks[j] < kMaxShrinks;
        clash = true;
      }
    return clash;
  }

  const LimitSurface& surface_;
  const LimitSurfaceEmbedding embedding_;
  const PackSurfaceOptions& o_;
  const std::vector<PackShape>& shapes_;
  const Seeds& seeds_;
  const std::vector<int>& shapeOf_;
  const std::vector<std::vector<Eigen::Vector3d>>& kept_;
  std::vector<EmbeddedCurve> curves_;
  std::vector<std::vector<Eigen::Vector3d>> x_;
  std::vector<double> angle_;
};

/** From each centre to the nearest other one, in 3D. */
std::vector<double> nearestCentres(const LimitSurface& surface, const std::vector<SurfacePoint>& centres) {
  std::vector<Eigen::Vector3d> x;
  for (const SurfacePoint& c : centres) x.push_back(surface.position(c));
  std::vector<double> nearest(x.size(), kInf);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const double d = (x[i] - x[j]).norm();
      nearest[i] = std::min(nearest[i], d);
      nearest[j] = std::min(nearest[j], d);
    }
  return nearest;
}

}  // namespace

std::optional<PackSurfaceSetup> start(const LimitSurface& surface, const PackSurfaceOptions& o,
                                      const PackProgressFraction& progress) {
  const NetworkParameters params = packParameters(kPackReferenceScale, o);
  const LimitSurfaceEmbedding embedding(surface);
  const std::vector<PackShape> shapes = shapesOf(o);

  PackSurfaceSetup set;
  set.surfaceArea = surfaceArea(embedding);
  const double uniform = o.sizing.empty()
                             ? std::sqrt(o.coverage * set.surfaceArea / (o.curves * meanShapeArea(shapes)))
                             : 0.0;
  checkSizes(o, uniform, params.rodRadius);

  Network net = o.keepOuts ? rescaled(*o.keepOuts, 1.0, params) : Network(surface.faceCount());
  net.setParameters(params);
  set.keptCurves = net.curveCount();
  std::vector<SurfacePoint> keptPoints;
  std::vector<std::vector<Eigen::Vector3d>> kept;
  for (const EmbeddedCurve& c : net.curves()) {
    keptPoints.insert(keptPoints.end(), c.points.begin(), c.points.end());
    kept.push_back(curvePositions(embedding, c));
  }

  const std::optional<Seeds> seeded = seed(surface, o, uniform, keptPoints, set.surfaceArea, progress);
  if (!seeded) return std::nullopt;
  const Seeds& seeds = *seeded;
  const int n = int(seeds.centres.size());
  set.centres = seeds.centres;
  set.seedAttempts = seeds.attempts;
  set.shapeOf = assignShapes(shapes, n, o.seed);
  const std::vector<double> nearest = nearestCentres(surface, seeds.centres);
  set.minCentreDistance = *std::min_element(nearest.begin(), nearest.end());
  std::vector<double> startScale(n);
  for (int i = 0; i < n; ++i) startScale[i] = std::min(0.5 * seeds.sizes[i], o.startFraction * 0.5 * nearest[i]);

  Placer placer(surface, o, shapes, seeds, set.shapeOf, kept);
  set.shrunkCurves = placer.placeAll(startScale, params.dMax);
  double targets = 0;
  std::optional<SizingSampler> field;
  if (!o.sizing.empty()) field.emplace(surface, o.sizing);
  for (int i = 0; i < n; ++i) {
    EmbeddedCurve& c = placer.curves()[i];
    c.targetScale = field ? field->curve(c) : uniform;
    targets += *c.targetScale;
    net.addCurve(std::move(c));
  }
  set.targetScale = targets / n;
  set.network = std::move(net);
  return set;
}

}  // namespace cw::core::pack
