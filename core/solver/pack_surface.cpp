#include "core/solver/pack_surface.h"

#include "core/mesh/mesh_validation.h"
#include "core/solver/curve_placement.h"
#include "core/solver/energies/segment_distance.h"
#include "core/solver/pack_sphere.h"
#include "core/util/input_error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>

namespace cw::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/** A circle whose target radius is below this many rod radii is mostly rod: it does not fit. */
constexpr double kMinTargetInRods = 3.0;
/** A start circle too close to another curve is halved at most this many times. */
constexpr int kMaxShrinks = 6;
/** A start circle whose edges, laid on the surface, are longer or shorter than their scaled
 *  rest length by more than this fraction is too large for the surface's curvature there. */
constexpr double kMaxStartStrain = 0.2;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Vertices of the tessellation on its boundary (edges used by one triangle).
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

}  // namespace

NetworkParameters packParameters(double scale, const PackSurfaceOptions& o) {
  if (!std::isfinite(o.rodRadius) || o.rodRadius <= 0) throw InputError("the rod radius must be a positive number");
  if (!std::isfinite(o.dMax) || o.dMax <= 0.5 * o.rodRadius)
    throw InputError("d_max must be a number above d_min (half the rod radius)");
  const double lambda = scale / kPackReferenceScale;
  NetworkParameters p;
  p.rodRadius = o.rodRadius * scale;
  p.dMax = o.dMax * scale;
  p.stiffness = o.stiffness;
  p.stiffness.stretching /= lambda;
  p.stiffness.scale /= lambda * lambda;
  p.stiffness.contact /= lambda * lambda;
  p.stiffness.pull /= lambda * lambda;
  p.connectionClearance *= lambda;
  validateNetworkParameters(p);
  return p;
}

int packSampleLevel(const LimitSurface& surface, int curves) {
  const double wanted = std::max(10000.0, 100.0 * curves);
  int level = 0;
  while (level < 4 && surface.faceCount() * std::pow(4.0, level) < wanted) ++level;
  return level;
}

std::vector<SurfacePoint> farthestPointSamples(const GeodesicDistance& geodesics, int n) {
  const LimitTessellation& t = geodesics.tessellation();
  const int triangles = int(t.triangles.rows());
  if (n < 1) throw InputError("farthest-point sampling needs at least one point");
  if (n > triangles)
    throw InputError("farthest-point sampling: " + std::to_string(n) + " points are more than the tessellation's " +
                     std::to_string(triangles) + " triangles");
  const Eigen::Vector3d third = Eigen::Vector3d::Constant(1.0 / 3);
  std::vector<double> nearest(t.positions.rows(), kInf);  // per vertex: to the closest source so far
  auto absorb = [&](std::vector<double>& into, const std::vector<SurfacePoint>& sources) {
    const auto d = geodesics.vertexDistances(sources);
    for (std::size_t v = 0; v < into.size(); ++v)
      if (std::isfinite((*d)[v])) into[v] = std::min(into[v], (*d)[v]);
  };
  // The triangle whose centroid (mean of its corners) is farthest; the lowest index on ties.
  auto farthest = [&](const std::vector<double>& dist) {
    int best = 0;
    double bestValue = -1;
    for (int f = 0; f < triangles; ++f) {
      const double v = dist[t.triangles(f, 0)] + dist[t.triangles(f, 1)] + dist[t.triangles(f, 2)];
      if (v > bestValue) best = f, bestValue = v;
    }
    return t.pointIn(best, third);
  };

  std::vector<SurfacePoint> samples;
  const std::vector<int> boundary = boundaryVertices(t);
  if (!boundary.empty()) {
    std::vector<SurfacePoint> sources;
    for (int v : boundary) sources.push_back(t.params[v]);
    absorb(nearest, sources);
  } else {
    std::vector<double> fromFirst(t.positions.rows(), kInf);
    absorb(fromFirst, {t.params[0]});
    samples.push_back(farthest(fromFirst));
    absorb(nearest, {samples.back()});
  }
  while (int(samples.size()) < n) {
    samples.push_back(farthest(nearest));
    absorb(nearest, {samples.back()});
  }
  return samples;
}

namespace {

void checkOptions(const PackSurfaceOptions& o) {
  if (o.curves < 1) throw InputError("packing needs at least one curve");
  if (o.iterations < 0) throw InputError("the number of iterations cannot be negative");
  if (!std::isfinite(o.coverage) || o.coverage <= 0) throw InputError("coverage must be a positive number");
  if (o.vertices < 3) throw InputError("a circle needs at least 3 vertices");
  if (!(o.startFraction > 0 && o.startFraction < 1)) throw InputError("start fraction must be in (0, 1)");
  if (o.sampleLevel < -1 || o.sampleLevel > 6) throw InputError("sample level must be between 0 and 6 (or -1)");
  packParameters(kPackReferenceScale, o);
}

/** The mesh's limit surface scaled to the reference size, and the factor back. */
struct Reference {
  double lambda = 1.0;  ///< model units per reference unit
  std::unique_ptr<LimitSurface> surface;
};

Reference atReferenceSize(const ControlMesh& mesh) {
  validateControlMesh(mesh);
  const Eigen::Vector3d lo = mesh.vertices.colwise().minCoeff(), hi = mesh.vertices.colwise().maxCoeff();
  Reference r;
  r.lambda = (hi - lo).norm() / kPackReferenceScale;
  ControlMesh scaled = mesh;
  scaled.vertices /= r.lambda;
  r.surface = std::make_unique<LimitSurface>(scaled);
  return r;
}

/** The start of the packing on the reference-size surface, in its units. */
PackSurfaceSetup start(const LimitSurface& surface, const PackSurfaceOptions& o) {
  const NetworkParameters params = packParameters(kPackReferenceScale, o);
  const LimitSurfaceEmbedding embedding(surface);

  PackSurfaceSetup set;
  set.surfaceArea = surfaceArea(embedding);
  set.targetScale = coverageTargetScale(o.coverage, set.surfaceArea, o.curves, o.vertices);
  if (set.targetScale < kMinTargetInRods * params.rodRadius)
    throw InputError("too many curves to fit: " + std::to_string(o.curves) + " circles at coverage " + num(o.coverage) +
                     " would have a radius of " + num(set.targetScale / params.rodRadius) + " rod radii, less than " +
                     num(kMinTargetInRods) + "; use fewer curves, a higher coverage or a thinner rod");
  const GeodesicDistance geodesics(surface, o.sampleLevel < 0 ? packSampleLevel(surface, o.curves) : o.sampleLevel);
  if (o.curves > geodesics.tessellation().triangles.rows() / 4)
    throw InputError("too many curves to fit: " + std::to_string(o.curves) + " curves for a sampling of " +
                     std::to_string(geodesics.tessellation().triangles.rows()) + " triangles");
  set.centres = farthestPointSamples(geodesics, o.curves);

  std::vector<Eigen::Vector3d> centre;
  for (const SurfacePoint& c : set.centres) centre.push_back(surface.position(c));
  std::vector<double> nearest(o.curves, kInf);  // from each centre to the nearest other one
  for (int i = 0; i < o.curves; ++i)
    for (int j = 0; j < i; ++j) {
      const double d = (centre[i] - centre[j]).norm();
      nearest[i] = std::min(nearest[i], d);
      nearest[j] = std::min(nearest[j], d);
    }
  set.minCentreDistance = *std::min_element(nearest.begin(), nearest.end());
  std::vector<double> startScale(o.curves);
  for (int i = 0; i < o.curves; ++i) startScale[i] = std::min(0.5 * set.targetScale, o.startFraction * 0.5 * nearest[i]);

  // Each circle flat in the tangent plane, its x axis along the world axis farthest from the
  // normal (circles are symmetric, so any direction will do). A placement that crosses the
  // boundary, or that the surface's curvature distorts (an edge off its scaled rest length by
  // more than kMaxStartStrain: the projection folded it over a ridge), is refused.
  const std::vector<Eigen::Vector2d> polygon = regularPolygon(o.vertices);
  std::vector<EmbeddedCurve> curves(o.curves);
  std::vector<std::vector<Eigen::Vector3d>> x(o.curves);
  auto place = [&](int i, double scale) {
    const Eigen::Vector3d n = surface.evaluate(set.centres[i]).normal;
    int axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    EmbeddedCurve c;
    try {
      c = makeEmbeddedCurve(embedding, set.centres[i], Eigen::Vector3d::Unit(axis), polygon, true, scale);
    } catch (const InputError&) {
      return false;
    }
    std::vector<Eigen::Vector3d> p;
    for (const SurfacePoint& q : c.points) p.push_back(surface.position(q));
    for (int e = 0; e < c.rest.edgeCount(); ++e) {
      const double strain = (p[c.rest.edgeEnd(e)] - p[e]).norm() / (scale * c.rest.edgeLengths[e]) - 1;
      if (!(std::abs(strain) <= kMaxStartStrain)) return false;
    }
    curves[i] = std::move(c);
    x[i] = std::move(p);
    return true;
  };
  std::vector<int> shrinks(o.curves, -1);
  std::vector<char> redo(o.curves, 1);
  const double clearance = params.dMax;
  for (;;) {
    for (int i = 0; i < o.curves; ++i) {
      if (!redo[i]) continue;
      do {
        if (++shrinks[i] > kMaxShrinks)
          throw InputError("curve " + std::to_string(i) + " cannot be started on the surface: at 1/" +
                           std::to_string(1 << kMaxShrinks) + " of the start size it still crosses the boundary " +
                           "or folds over the surface");
      } while (!place(i, startScale[i] * std::pow(0.5, shrinks[i])));
      redo[i] = 0;
    }
    // Pairs within d_max of each other: both start smaller.
    bool clash = false;
    for (int i = 0; i < o.curves; ++i)
      for (int j = 0; j < i; ++j) {
        if (polylineDistance(x[i], x[j], clearance) > clearance) continue;
        if (shrinks[i] >= kMaxShrinks && shrinks[j] >= kMaxShrinks)
          throw InputError("too many curves to fit: curves " + std::to_string(j) + " and " + std::to_string(i) +
                           " cannot be started apart (they stay within d_max = " + num(clearance) +
                           " of each other at 1/" + std::to_string(1 << kMaxShrinks) +
                           " of the start size); use fewer curves or a thinner rod");
        redo[i] = shrinks[i] < kMaxShrinks;
        redo[j] = shrinks[j] < kMaxShrinks;
        clash = true;
      }
    if (!clash) break;
  }

  Network net(surface.faceCount());
  net.setParameters(params);
  for (int i = 0; i < o.curves; ++i) {
    if (shrinks[i] > 0) ++set.shrunkCurves;
    curves[i].targetScale = set.targetScale;
    net.addCurve(std::move(curves[i]));
  }
  set.network = std::move(net);
  return set;
}

/** A network of the packing (no connections, pins or pulls) scaled by lambda. */
Network rescaled(const Network& net, double lambda, const NetworkParameters& params) {
  Network out(net.faceCount());
  out.setParameters(params);
  for (EmbeddedCurve c : net.curves()) {
    c.scale *= lambda;
    if (c.targetScale) *c.targetScale *= lambda;
    out.addCurve(std::move(c));
  }
  return out;
}

}  // namespace

PackSurfaceSetup makePackSurface(const ControlMesh& mesh, const PackSurfaceOptions& o) {
  checkOptions(o);
  const Reference ref = atReferenceSize(mesh);
  PackSurfaceSetup set = start(*ref.surface, o);
  const double l = ref.lambda;
  set.network = rescaled(set.network, l, packParameters(l * kPackReferenceScale, o));
  set.targetScale *= l;
  set.surfaceArea *= l * l;
  set.minCentreDistance *= l;
  return set;
}

PackSurfaceResult packSurface(const ControlMesh& mesh, const PackSurfaceOptions& o,
                              const std::function<bool(int, const StepReport&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  checkOptions(o);
  const Reference ref = atReferenceSize(mesh);
  const PackSurfaceSetup set = start(*ref.surface, o);
  const LimitSurfaceEmbedding embedding(*ref.surface);
  std::vector<int> all(o.curves);
  for (int i = 0; i < o.curves; ++i) all[i] = i;
  NetworkSolver solver(embedding, set.network, all);

  const double l = ref.lambda;
  PackSurfaceResult res;
  res.centres = set.centres;
  res.surfaceArea = set.surfaceArea * l * l;
  res.targetScale = set.targetScale * l;
  res.shrunkCurves = set.shrunkCurves;
  res.dofs = solver.dofCount();
  for (int it = 0; it < o.iterations; ++it) {
    const auto s0 = std::chrono::steady_clock::now();
    const StepReport r = solver.step();
    res.secondsPerIteration.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count());
    res.energy.push_back(solver.energy().total());
    if (r.status == StepReport::Status::Rejected) ++res.rejectedSteps;
    if (progress && !progress(it, r)) {
      res.cancelled = true;
      break;
    }
    if (r.status == StepReport::Status::Converged) {
      res.converged = true;
      break;
    }
  }
  res.network = rescaled(solver.network(), l, packParameters(l * kPackReferenceScale, o));
  res.dMin = res.network.parameters().dMin();
  res.minCurveDistance = solver.minCurveDistance() * l;
  res.intersectionCuts = solver.intersectionCuts();
  res.totalSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace cw::core
