#include "core/fabrication/fabrication.h"

#include "core/fabrication/capsule_union.h"
#include "core/util/input_error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <unordered_map>

namespace cw::core {
namespace {

using Eigen::Vector3d;

/** Chord tolerance of the resampled splines, as a fraction of the rod radius: below the tenth
 *  that is enough to look smooth, so that with the contouring error the surface stays within a
 *  twentieth of the radius of the ideal tube. */
constexpr double kChordToleranceFraction = 1.0 / 40.0;
/** A rod radius above this fraction of the model size swallows the model. */
constexpr double kMaxRadiusFraction = 0.1;
/** The coarsest voxel that still resolves a tube: half its radius. */
constexpr double kMaxVoxelFraction = 0.5;
constexpr double kMemoryShare = 0.75;  // of the available memory, when no budget is given
constexpr double kJointBallFactor = 1.0;  // joint ball radius over the rod radius
/** Progress shares of the phases. */
constexpr double kMeshShare = 0.7, kCheckShare = 0.95;
/** The memory check looks for a voxel that fits in steps of this factor. */
constexpr double kVoxelSearchStep = 1.1;
/** More loose parts than this are warned about in one line. */
constexpr std::size_t kLoosePartsNamedOneByOne = 5;

std::string mm(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x << " mm";
  return s.str();
}

struct Resolved {
  double mmPerUnit = 1.0, modelSize = 0.0, voxel = 0.0;
  std::vector<double> radius;  // per curve, mm
};

double checkedRadius(double r, double modelSize, const std::string& what) {
  if (!(std::isfinite(r) && r > 0)) throw InputError(what + " must be positive (got " + mm(r) + ")");
  if (r > kMaxRadiusFraction * modelSize)
    throw InputError(what + " of " + mm(r) + " swallows the model (its size is " + mm(modelSize) + "): at most " +
                     mm(kMaxRadiusFraction * modelSize));
  return r;
}

Resolved resolve(const Network& network, const EmbeddingSurface& surface, const ProjectParameters& p,
                 const FabricationOptions& o) {
  if (network.curveCount() == 0) throw InputError("the network has no curves to export");
  Resolved r;
  r.modelSize = o.modelSizeMm > 0 ? o.modelSizeMm : p.modelSizeMm;
  if (!(std::isfinite(o.modelSizeMm) && o.modelSizeMm >= 0) || !(std::isfinite(r.modelSize) && r.modelSize > 0))
    throw InputError("the model size must be positive");
  if (!(surface.scale() > 0)) throw InputError("the surface has no extent");
  r.mmPerUnit = r.modelSize / surface.scale();
  const double base = o.rodRadiusMm != 0 ? o.rodRadiusMm : p.rodRadius * r.mmPerUnit;
  checkedRadius(base, r.modelSize, "the rod radius");
  r.radius.assign(static_cast<std::size_t>(network.curveCount()), base);
  for (const auto& [curve, radius] : o.curveRadiusMm) {
    if (curve < 0 || curve >= network.curveCount())
      throw InputError("a radius is given for curve " + std::to_string(curve) + ", but the network has " +
                       std::to_string(network.curveCount()) + " curves");
    r.radius[static_cast<std::size_t>(curve)] = checkedRadius(radius, r.modelSize, "curve " + std::to_string(curve) + "'s radius");
  }
  const double thinnest = *std::min_element(r.radius.begin(), r.radius.end());
  r.voxel = o.voxelMm != 0 ? o.voxelMm : thinnest / kDefaultVoxelsPerRadius;
  if (!(std::isfinite(r.voxel) && r.voxel > 0)) throw InputError("the voxel size must be positive");
  if (r.voxel > kMaxVoxelFraction * thinnest)
    throw InputError("a voxel of " + mm(r.voxel) + " is too coarse for rods of radius " + mm(thinnest) +
                     ": at most " + mm(kMaxVoxelFraction * thinnest));
  if (!(o.minFeatureMm >= 0 && std::isfinite(o.minFeatureMm))) throw InputError("the minimum feature size must not be negative");
  if (!(o.gapMm >= 0 && std::isfinite(o.gapMm))) throw InputError("the gap must not be negative");
  return r;
}

/** The curves' vertices on the surface, in mm. */
std::vector<std::vector<Vector3d>> curveVertices(const Network& network, const EmbeddingSurface& surface,
                                                 double mmPerUnit) {
  std::vector<std::vector<Vector3d>> out;
  for (int c = 0; c < network.curveCount(); ++c) {
    const EmbeddedCurve& curve = network.curve(c);
    for (std::size_t i = 0; i < curve.points.size(); ++i)
      network.checkSurfacePoint(curve.points[i], "curve " + std::to_string(c) + ", vertex " + std::to_string(i));
    std::vector<SurfaceEval> e(curve.points.size());
    surface.evaluate(curve.points, e);
    std::vector<Vector3d> x;
    for (const SurfaceEval& s : e) {
      if (!s.x.allFinite()) throw InputError("curve " + std::to_string(c) + " has a point that is not finite");
      x.push_back(mmPerUnit * s.x);
    }
    out.push_back(std::move(x));
  }
  return out;
}

Vector3d pointAt(const RestShape& rest, const std::vector<Vector3d>& x, double t) {
  const CurveLocation l = locateOnCurve(rest, t);
  return (1 - l.weight) * x[static_cast<std::size_t>(rest.edgeStart(l.edge))] +
         l.weight * x[static_cast<std::size_t>(rest.edgeEnd(l.edge))];
}

std::vector<CurveJoint> connectionJoints(const Network& network, const std::vector<std::vector<Vector3d>>& x) {
  std::vector<CurveJoint> out;
  for (const Connection& c : network.connections())
    out.push_back({c.curveA, c.curveB, pointAt(network.curve(c.curveA).rest, x[c.curveA], c.tA),
                   pointAt(network.curve(c.curveB).rest, x[c.curveB], c.tB)});
  return out;
}

/** Curve capsules, then per joint a bridge between its two points and a ball between them. */
std::vector<Capsule> solidCapsules(const std::vector<SpaceCurve>& curves, const std::vector<CurveJoint>& joints) {
  std::vector<Capsule> caps;
  for (int c = 0; c < static_cast<int>(curves.size()); ++c) appendCurveCapsules(curves[c], c, caps);
  for (const CurveJoint& j : joints) {
    const double ra = curves[j.curveA].radius, rb = curves[j.curveB].radius;
    caps.push_back({j.a, j.b, std::min(ra, rb), -1});
    const Vector3d mid = 0.5 * (j.a + j.b);
    caps.push_back({mid, mid, kJointBallFactor * std::max(ra, rb), -1});
  }
  return caps;
}

void checkMemory(const std::vector<Capsule>& caps, double voxel, double coarsest, double budget) {
  const MeshingEstimate e = estimateMeshing(caps, voxel);
  if (e.bytes <= budget) return;
  double coarser = voxel;  // the estimate falls as voxel^-2 to voxel^-3: find one that fits
  while (coarser <= coarsest && estimateMeshing(caps, coarser).bytes > budget) coarser *= kVoxelSearchStep;
  std::ostringstream s;
  s.precision(3);
  s << "a voxel of " << mm(voxel) << " would need about " << e.bytes / 1e9 << " GB of memory, but only "
    << budget / 1e9 << " GB can be used: ";
  if (coarser <= coarsest) s << "use a voxel of at least " << mm(coarser);
  else s << "even the coarsest voxel (" << mm(coarsest) << ") would not fit";
  throw InputError(s.str());
}

/** The component each curve lies in: that of the solid vertex nearest to its first point. */
std::vector<int> curveComponents(const std::vector<SpaceCurve>& curves, const SolidMesh& solid,
                                 const SolidCheck& check) {
  double cell = 0.0;
  for (const SpaceCurve& c : curves) cell = std::max(cell, 2 * c.radius);
  auto key = [cell](const Vector3d& x) {
    const Eigen::Vector3i k = (x / cell).array().floor().cast<int>();
    return (static_cast<std::int64_t>(k.x()) * 73856093) ^ (static_cast<std::int64_t>(k.y()) * 19349663) ^
           (static_cast<std::int64_t>(k.z()) * 83492791);
  };
  std::vector<Vector3d> probes;
  for (const SpaceCurve& c : curves) probes.push_back(c.points.front());
  std::unordered_map<std::int64_t, std::vector<int>> near;  // only the cells around the probes
  for (const Vector3d& p : probes)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) near.try_emplace(key(p + cell * Vector3d(dx, dy, dz)));
  for (int v = 0; v < static_cast<int>(solid.vertices.size()); ++v) {
    const auto it = near.find(key(solid.vertices[v]));
    if (it != near.end()) it->second.push_back(v);
  }
  std::vector<int> out;
  for (const Vector3d& p : probes) {
    int best = -1;
    double bestD = INFINITY;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          for (int v : near[key(p + cell * Vector3d(dx, dy, dz))])
            if (double d = (solid.vertices[v] - p).squaredNorm(); d < bestD) bestD = d, best = v;
    out.push_back(best < 0 ? -1 : check.vertexComponent[static_cast<std::size_t>(best)]);
  }
  return out;
}

std::vector<SolidPart> partsOf(const std::vector<SpaceCurve>& curves, const SolidMesh& solid, const SolidCheck& check) {
  std::vector<SolidPart> parts(static_cast<std::size_t>(check.components));
  std::vector<Eigen::AlignedBox3d> boxes(parts.size());
  for (std::size_t v = 0; v < solid.vertices.size(); ++v)
    if (check.vertexComponent[v] >= 0) boxes[static_cast<std::size_t>(check.vertexComponent[v])].extend(solid.vertices[v]);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    parts[i].volume = check.componentVolume[i];
    parts[i].centre = boxes[i].center();
    parts[i].extent = boxes[i].diagonal().norm();
  }
  const std::vector<int> of = curveComponents(curves, solid, check);
  for (int c = 0; c < static_cast<int>(of.size()); ++c)
    if (of[c] >= 0) parts[static_cast<std::size_t>(of[c])].curves.push_back(c);
  std::stable_sort(parts.begin(), parts.end(), [](const SolidPart& a, const SolidPart& b) { return a.volume > b.volume; });
  return parts;
}

std::string curveList(const std::vector<int>& curves) {
  std::ostringstream s;
  s << (curves.size() == 1 ? "curve " : "curves ");
  for (std::size_t i = 0; i < curves.size(); ++i) s << (i ? ", " : "") << curves[i];
  return curves.empty() ? "no curve" : s.str();
}

void addLoosePartWarnings(PrintabilityReport& r) {
  const char* fate = r.looseDropped ? "was left out of the export" : "is not joined to the main part and falls out of the print";
  const std::size_t loose = r.parts.size() - 1;
  if (loose > kLoosePartsNamedOneByOne) {  // one line for many
    std::vector<int> curves;
    for (std::size_t i = 1; i < r.parts.size(); ++i) curves.insert(curves.end(), r.parts[i].curves.begin(), r.parts[i].curves.end());
    std::sort(curves.begin(), curves.end());
    r.warnings.push_back(std::to_string(loose) + " loose parts (" + curveList(curves) + ") " +
                         (r.looseDropped ? "were left out of the export" : "are not joined to the main part and fall out of the print"));
    return;
  }
  for (std::size_t i = 1; i < r.parts.size(); ++i) {
    std::ostringstream s;
    s.precision(3);
    s << "loose part (" << curveList(r.parts[i].curves) << ", " << r.parts[i].volume << " mm^3) " << fate;
    r.warnings.push_back(s.str());
  }
}

void addWarnings(PrintabilityReport& r) {
  addLoosePartWarnings(r);
  if (r.minRodDiameter < r.minFeature)
    r.warnings.push_back("the rod diameter of " + mm(r.minRodDiameter) + " is below the printer's minimum feature size of " +
                         mm(r.minFeature));
  if (!r.nearMisses.empty())
    r.warnings.push_back(std::to_string(r.nearMisses.size()) +
                         " near miss(es): unconnected tubes closer than their diameter plus " + mm(r.gap) +
                         " (they fuse or print as thin bridges)");
}

PrintabilityReport report(const Network& network, const Resolved& res, const FabricationOptions& o,
                          const std::vector<SpaceCurve>& curves, const std::vector<CurveJoint>& joints,
                          const SolidMesh& solid, const SolidCheck& check) {
  PrintabilityReport r;
  Eigen::AlignedBox3d box;
  for (const Vector3d& v : solid.vertices) box.extend(v);
  r.boxMin = box.min();
  r.boxMax = box.max();
  r.volume = check.volume;
  r.area = check.area;
  r.triangles = solid.triangles.size();
  r.vertices = solid.vertices.size();
  r.parts = partsOf(curves, solid, check);
  r.nearMisses = findNearMisses(curves, joints, o.gapMm);
  r.minRodDiameter = 2 * *std::min_element(res.radius.begin(), res.radius.end());
  r.minFeature = o.minFeatureMm;
  r.gap = o.gapMm;
  r.voxel = res.voxel;
  r.modelSize = res.modelSize;
  r.millimetresPerUnit = res.mmPerUnit;
  r.curves = network.curveCount();
  r.connections = static_cast<int>(network.connections().size());
  r.looseDropped = o.mainPartOnly && r.parts.size() > 1;
  addWarnings(r);
  return r;
}

/** Keeps only the largest part of the solid; the report's figures then describe what is kept
 *  (its parts still list what was left out). */
void keepMainPart(FabricationResult& f) {
  SolidCheck& c = f.check;
  const int main = static_cast<int>(std::max_element(c.componentVolume.begin(), c.componentVolume.end()) -
                                    c.componentVolume.begin());
  SolidMesh kept;
  std::vector<int> index(f.solid.vertices.size(), -1);
  for (std::size_t v = 0; v < f.solid.vertices.size(); ++v)
    if (c.vertexComponent[v] == main) index[v] = static_cast<int>(kept.vertices.size()), kept.vertices.push_back(f.solid.vertices[v]);
  double area = 0.0;
  for (const Eigen::Vector3i& t : f.solid.triangles) {
    if (index[static_cast<std::size_t>(t[0])] < 0) continue;
    kept.triangles.emplace_back(index[t[0]], index[t[1]], index[t[2]]);
    area += 0.5 * (f.solid.vertices[t[1]] - f.solid.vertices[t[0]]).cross(f.solid.vertices[t[2]] - f.solid.vertices[t[0]]).norm();
  }
  c.volume = c.componentVolume[static_cast<std::size_t>(main)];
  c.componentVolume = {c.volume};
  c.components = 1;
  c.vertexComponent.assign(kept.vertices.size(), 0);
  c.area = area;
  f.solid = std::move(kept);
  Eigen::AlignedBox3d box;
  for (const Vector3d& v : f.solid.vertices) box.extend(v);
  PrintabilityReport& r = f.report;
  r.boxMin = box.min();
  r.boxMax = box.max();
  r.volume = c.volume;
  r.area = c.area;
  r.triangles = f.solid.triangles.size();
  r.vertices = f.solid.vertices.size();
}

struct Meshed {
  SolidMesh solid;
  SolidCheck check;
  int attempts = 0, voidsFilled = 0;
  double adaptivity = 0.0;
  bool projected = true;
};

/** Meshes and checks; if the check fails, tries again on a lattice shifted by half a voxel
 *  (and without adaptivity: OpenVDB's adaptive merging can make the surface cross itself where
 *  tubes meet), then once more without projecting the vertices onto the exact tubes (moved
 *  onto the tubes, vertices where two tubes nearly touch can cross; the contour alone is a
 *  little thin but does not). Nothing when cancelled; InputError when every try fails. */
std::optional<Meshed> meshAndCheck(const std::vector<Capsule>& caps, const Resolved& res, const FabricationOptions& o,
                                   const std::function<bool(double)>& progress) {
  constexpr int kAttempts = 3;
  std::string problem;
  Meshed m;
  for (m.attempts = 1; m.attempts <= kAttempts; ++m.attempts) {
    VoxelMeshOptions vo;
    vo.voxelSize = res.voxel;
    vo.adaptivity = m.attempts == 1 ? o.adaptivity : 0.0;
    vo.threads = o.threads;
    vo.gridOffset = Vector3d::Constant(m.attempts == 2 ? 0.5 : 0.0);
    vo.projectToSurface = m.attempts < 3;
    auto solid = meshCapsuleUnion(caps, vo, [&](double f) { return !progress || progress(kMeshShare * f); });
    if (!solid) return std::nullopt;
    m.voidsFilled = fillVoids(*solid);
    m.check = checkSolid(*solid, o.threads);
    problem = m.check.problem();
    m.adaptivity = vo.adaptivity;
    m.projected = vo.projectToSurface;
    if (problem.empty()) {
      m.solid = std::move(*solid);
      return m;
    }
  }
  throw InputError("the solid failed its check: " + problem + " (tried two voxel lattices, and without projection); try another voxel size");
}

}  // namespace

double availableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (in >> key >> kb) {
    if (key == "MemAvailable:") return kb * 1024.0;
    in.ignore(1 << 10, '\n');
  }
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

std::optional<FabricationResult> fabricateSolid(const Network& network, const EmbeddingSurface& surface,
                                                const ProjectParameters& parameters, const FabricationOptions& options,
                                                const std::function<bool(double)>& progress) {
  const Resolved res = resolve(network, surface, parameters, options);
  const auto vertices = curveVertices(network, surface, res.mmPerUnit);
  std::vector<SpaceCurve> curves;
  for (int c = 0; c < network.curveCount(); ++c) {
    const double r = res.radius[static_cast<std::size_t>(c)];
    const bool closed = network.curve(c).rest.closed;
    curves.push_back({resampleCatmullRom(vertices[c], closed, kChordToleranceFraction * r), closed, r});
  }
  const std::vector<CurveJoint> joints = connectionJoints(network, vertices);
  const std::vector<Capsule> caps = solidCapsules(curves, joints);
  const double thinnest = *std::min_element(res.radius.begin(), res.radius.end());
  checkMemory(caps, res.voxel, kMaxVoxelFraction * thinnest,
              options.memoryBudgetBytes > 0 ? options.memoryBudgetBytes : kMemoryShare * availableMemoryBytes());
  if (progress && !progress(0.0)) return std::nullopt;

  auto meshed = meshAndCheck(caps, res, options, progress);
  if (!meshed || (progress && !progress(kCheckShare))) return std::nullopt;
  FabricationResult out;
  out.solid = std::move(meshed->solid);
  out.check = std::move(meshed->check);
  out.report = report(network, res, options, curves, joints, out.solid, out.check);
  out.report.attempts = meshed->attempts;
  out.report.voidsFilled = meshed->voidsFilled;
  out.report.adaptivity = meshed->adaptivity;
  out.report.projected = meshed->projected;
  if (!meshed->projected)
    out.report.warnings.push_back("the solid's surface was left where the voxel contour put it (moved onto the exact tubes "
                                  "it crossed itself): rods are slightly thinner than designed (about 0.75% of the radius "
                                  "at a voxel of a fifth of it); a finer voxel brings them closer");
  if (out.report.looseDropped) keepMainPart(out);
  if (progress && !progress(1.0)) return std::nullopt;
  return out;
}

}  // namespace cw::core
