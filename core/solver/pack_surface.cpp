#include "core/solver/pack_surface.h"

#include "core/mesh/mesh_validation.h"
#include "core/solver/dart_throwing.h"
#include "core/solver/pack_surface_internals.h"
#include "core/solver/sizing_field.h"
#include "core/util/input_error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace cw::core {

using pack::kInf;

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

SizingSampler::SizingSampler(const LimitSurface& surface, std::span<const double> sizing)
    : surface_(surface), prepared_(surface.prepareField(sizing)) {}

double SizingSampler::at(const SurfacePoint& p) const {
  // Loop's basis functions are non-negative, so a positive field stays positive; the floor
  // only guards rounding.
  return std::max(surface_.evaluatePreparedField(prepared_, p), 1e-300);
}

double SizingSampler::curve(const EmbeddedCurve& curve) const {
  const int n = curve.rest.vertexCount();
  std::vector<Eigen::Vector3d> x(n);
  for (int i = 0; i < n; ++i) x[i] = surface_.position(curve.points[i]);
  std::vector<double> voronoi(n, 0.0);
  for (int e = 0; e < curve.rest.edgeCount(); ++e) {
    const int a = curve.rest.edgeStart(e), b = curve.rest.edgeEnd(e);
    const double half = 0.5 * (x[b] - x[a]).norm();
    voronoi[a] += half;
    voronoi[b] += half;
  }
  double sum = 0, length = 0;
  for (int i = 0; i < n; ++i) sum += voronoi[i] * at(curve.points[i]), length += voronoi[i];
  return length > 0 ? sum / length : at(curve.points[0]);
}

double sizingAt(const LimitSurface& surface, std::span<const double> sizing, const SurfacePoint& p) {
  return SizingSampler(surface, sizing).at(p);
}

double curveSizing(const LimitSurface& surface, std::span<const double> sizing, const EmbeddedCurve& curve) {
  return SizingSampler(surface, sizing).curve(curve);
}

double packCoverage(const Network& net, int first, double surfaceArea) {
  double flat = 0;
  for (int i = first; i < net.curveCount(); ++i) {
    const EmbeddedCurve& c = net.curve(i);
    // The rest polygon's area from its edge lengths and turning is not at hand: rebuild it.
    std::vector<Eigen::Vector2d> p(c.rest.vertexCount());
    double heading = 0;
    Eigen::Vector2d at = Eigen::Vector2d::Zero();
    for (int e = 0; e < c.rest.edgeCount(); ++e) {
      p[e] = at;
      if (e > 0) heading += 2 * std::atan(0.5 * c.rest.curvatures[e]);
      at += c.rest.edgeLengths[e] * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    }
    double a = 0;
    for (std::size_t k = 0; k < p.size(); ++k) a += p[k].x() * p[(k + 1) % p.size()].y() - p[(k + 1) % p.size()].x() * p[k].y();
    flat += 0.5 * std::abs(a) * c.scale * c.scale;
  }
  return flat / surfaceArea;
}

namespace pack {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::vector<PackShape> shapesOf(const PackSurfaceOptions& o) {
  return o.shapes.empty() ? std::vector<PackShape>{circleShape(o.vertices)} : o.shapes;
}

void checkOptions(const PackSurfaceOptions& o, int controlVertices) {
  if (o.density == 0 && o.curves < 1) throw InputError("packing needs at least one curve");
  if (!(o.density >= 0 && o.density <= 1)) throw InputError("the density must be a number in (0, 1]");
  if (o.density > 0 && o.sizing.empty())
    throw InputError("a density needs a sizing field (the sizes say how many fit); without one, give a count");
  if (o.density > 0 && o.seeding != PackSeeding::DartThrowing)
    throw InputError("a density needs dart throwing (farthest-point sampling places a count)");
  if (o.iterations < 0) throw InputError("the number of iterations cannot be negative");
  if (!std::isfinite(o.coverage) || o.coverage <= 0) throw InputError("coverage must be a positive number");
  if (o.vertices < 3) throw InputError("a circle needs at least 3 vertices");
  if (!(o.startFraction > 0 && o.startFraction < 1)) throw InputError("start fraction must be in (0, 1)");
  if (o.sampleLevel < -1 || o.sampleLevel > 6) throw InputError("sample level must be between 0 and 6 (or -1)");
  if (!(o.untilRelativeChange >= 0 && std::isfinite(o.untilRelativeChange)))
    throw InputError("the stop criterion (relative energy change) must be a number of 0 or more");
  if (o.threads < 0) throw InputError("the number of threads cannot be negative");
  if (!(o.fixedDirection.allFinite() && o.fixedDirection.norm() > 0))
    throw InputError("the fixed orientation needs a direction that is not zero");
  for (const PackShape& s : o.shapes) {
    if (!(std::isfinite(s.weight) && s.weight > 0))
      throw InputError("the weight of curve \"" + s.name + "\" must be a positive number");
    if (s.polygon.size() < 3) throw InputError("curve \"" + s.name + "\" has fewer than 3 vertices");
  }
  if (!o.sizing.empty()) validateSizing(o.sizing, controlVertices);
  packParameters(kPackReferenceScale, o);
}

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

PackSurfaceOptions atReference(const PackSurfaceOptions& o, double lambda) {
  PackSurfaceOptions r = o;
  for (double& s : r.sizing) s /= lambda;
  if (o.keepOuts) {
    r.keepOuts = rescaled(*o.keepOuts, 1.0 / lambda, o.keepOuts->parameters());
  }
  return r;
}

Network rescaled(const Network& net, double lambda, const NetworkParameters& params) {
  Network out(net.faceCount());
  out.setParameters(params);
  for (EmbeddedCurve c : net.curves()) {
    c.scale *= lambda;
    if (c.targetScale) *c.targetScale *= lambda;
    out.addCurve(std::move(c));
  }
  for (const Connection& c : net.connections()) out.addConnection(c);
  for (const Pin& p : net.pins()) out.addPin(p);
  for (int c : net.locked()) out.setLocked(c, true);
  return out;
}

}  // namespace pack

namespace {

/** Checks the options against the mesh and brings them to the reference size. */
struct Prepared {
  pack::Reference ref;
  PackSurfaceOptions options;  ///< in reference units
};

Prepared prepare(const ControlMesh& mesh, const PackSurfaceOptions& o) {
  validateControlMesh(mesh);
  pack::checkOptions(o, int(mesh.vertices.rows()));
  if (o.keepOuts && o.keepOuts->curveCount() > 0 && o.keepOuts->faceCount() != int(mesh.faces.rows()))
    throw InputError("the kept curves lie on a mesh of " + std::to_string(o.keepOuts->faceCount()) +
                     " faces, not on this one of " + std::to_string(mesh.faces.rows()));
  Prepared p{pack::atReferenceSize(mesh), {}};
  p.options = pack::atReference(o, p.ref.lambda);
  return p;
}

/** The solved network in the model's units: the kept curves exactly as given (no round trip
 *  through the reference size), then the packed ones scaled back. */
Network inModelUnits(const Network& solved, int kept, double lambda, const PackSurfaceOptions& model) {
  const NetworkParameters params = packParameters(lambda * kPackReferenceScale, model);
  if (kept == 0) return pack::rescaled(solved, lambda, params);
  Network out = pack::rescaled(*model.keepOuts, 1.0, params);
  for (int i = kept; i < solved.curveCount(); ++i) {
    EmbeddedCurve c = solved.curve(i);
    c.scale *= lambda;
    if (c.targetScale) *c.targetScale *= lambda;
    out.addCurve(std::move(c));
  }
  return out;
}

}  // namespace

PackGrowth::PackGrowth(const LimitSurface& surface, std::vector<double> sizing, std::vector<int> curves,
                       double untilRelativeChange, int maxIterations)
    : curves_(std::move(curves)), until_(untilRelativeChange), maxIterations_(maxIterations) {
  if (!sizing.empty()) sizing_.emplace(surface, sizing);
}

bool PackGrowth::afterStep(NetworkSolver& solver, int iterations) {
  if (sizing_) {
    const Network& net = solver.network();
    std::vector<std::optional<double>> targets(net.curveCount());
    for (int i = 0; i < net.curveCount(); ++i) targets[i] = net.curve(i).targetScale;
    for (int i : curves_) targets[i] = sizing_->curve(net.curve(i));
    solver.setTargetScales(targets);
  }
  energy_.push_back(solver.energy().total());
  // The energy fell by less than until_ of itself over the last kPackSettleWindow steps.
  if (until_ > 0 && int(energy_.size()) > kPackSettleWindow) {
    const double now = energy_.back(), before = energy_[energy_.size() - 1 - kPackSettleWindow];
    settled_ = before - now < until_ * std::abs(now);
  }
  return !settled_ && (maxIterations_ <= 0 || iterations < maxIterations_);
}

PackSurfaceSetup makePackSurface(const ControlMesh& mesh, const PackSurfaceOptions& o) {
  return *makePackSurface(mesh, o, {});
}

std::optional<PackSurfaceSetup> makePackSurface(const ControlMesh& mesh, const PackSurfaceOptions& o,
                                                const PackProgressFraction& progress) {
  const Prepared p = prepare(mesh, o);
  std::optional<PackSurfaceSetup> started = pack::start(*p.ref.surface, p.options, progress);
  if (!started) return std::nullopt;
  PackSurfaceSetup& set = *started;
  const double l = p.ref.lambda;
  set.network = inModelUnits(set.network, set.keptCurves, l, o);
  set.targetScale *= l;
  set.surfaceArea *= l * l;
  set.minCentreDistance *= l;
  if (progress) progress(1.0);
  return started;
}

PackSurfaceResult packSurface(const ControlMesh& mesh, const PackSurfaceOptions& options, const PackProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const Prepared p = prepare(mesh, options);
  const PackSurfaceOptions& o = p.options;
  const PackSurfaceSetup set = *pack::start(*p.ref.surface, o);
  const LimitSurfaceEmbedding embedding(*p.ref.surface);
  std::vector<int> packed;
  for (int i = set.keptCurves; i < set.network.curveCount(); ++i) packed.push_back(i);
  SolverSettings settings;
  settings.threads = o.threads;
  NetworkSolver solver(embedding, set.network, packed, settings);

  const double l = p.ref.lambda;
  PackSurfaceResult res;
  res.keptCurves = set.keptCurves;
  res.centres = set.centres;
  res.shapeOf = set.shapeOf;
  res.surfaceArea = set.surfaceArea * l * l;
  res.targetScale = set.targetScale * l;
  res.shrunkCurves = set.shrunkCurves;
  res.dofs = solver.dofCount();
  PackGrowth growth(*p.ref.surface, o.sizing, packed, o.untilRelativeChange, 0);
  for (int it = 0; it < o.iterations; ++it) {
    const auto s0 = std::chrono::steady_clock::now();
    const StepReport r = solver.step();
    const bool goOn = r.status == StepReport::Status::Rejected || growth.afterStep(solver, it + 1);
    res.secondsPerIteration.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count());
    res.energy.push_back(solver.energy().total());
    res.coverage.push_back(packCoverage(solver.network(), set.keptCurves, set.surfaceArea));
    if (r.status == StepReport::Status::Rejected) ++res.rejectedSteps;
    if (progress && !progress(PackStep{it, r, solver.network(), *p.ref.surface, res.coverage.back()})) {
      res.cancelled = true;
      break;
    }
    if (r.status == StepReport::Status::Converged) {
      res.converged = true;
      break;
    }
    if (!goOn) {
      res.settled = true;
      break;
    }
  }
  res.network = inModelUnits(solver.network(), set.keptCurves, l, options);
  res.dMin = res.network.parameters().dMin();
  res.minCurveDistance = solver.minCurveDistance() * l;
  res.intersectionCuts = solver.intersectionCuts();
  res.totalSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace cw::core
