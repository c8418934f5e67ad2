#include "core/solver/pack_shapes.h"

#include "core/library/curve_sampling.h"
#include "core/library/presets.h"
#include "core/solver/curve_placement.h"
#include "core/util/input_error.h"
#include "core/util/random.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numeric>

namespace cw::core {
namespace {

/** Below this share of the larger principal curvature the two count as equal (an umbilic, a
 *  plane): no direction is preferred. */
constexpr double kUmbilicShare = 0.01;
/** A fixed direction closer than this to the normal (cosine; 25 degrees) projects too short. */
constexpr double kNearNormalCosine = 0.9063;

double signedArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d &q = p[i], &r = p[(i + 1) % p.size()];
    a += q.x() * r.y() - r.x() * q.y();
  }
  return 0.5 * a;
}

Eigen::Vector2d areaCentroid(const std::vector<Eigen::Vector2d>& p, double area) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d &q = p[i], &r = p[(i + 1) % p.size()];
    c += (q + r) * (q.x() * r.y() - r.x() * q.y());
  }
  return c / (6 * area);
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

double PackShape::area() const { return std::abs(signedArea(polygon)); }

PackShape packShapeFromLibrary(const LibraryCurve& curve, double weight, int vertices) {
  if (!(std::isfinite(weight) && weight > 0))
    throw InputError("the weight of curve \"" + curve.name + "\" must be a positive number");
  if (!curve.closed)
    throw InputError("curve \"" + curve.name + "\" is open; packing grows closed curves");
  std::vector<Eigen::Vector2d> p = (vertices > 0 ? sampleRestState(curve, vertices) : sampleRestState(curve)).points;
  double a = signedArea(p);
  if (!(std::abs(a) > 1e-12 * std::max(1.0, p.front().squaredNorm())))
    throw InputError("curve \"" + curve.name + "\" encloses no area and cannot be packed");
  if (a < 0) {  // clockwise in the editor: reverse, so every packed curve turns the same way
    std::reverse(p.begin() + 1, p.end());
    a = -a;
  }
  const Eigen::Vector2d c = areaCentroid(p, a);
  const double k = std::sqrt(M_PI / a);
  for (auto& q : p) q = (q - c) * k;
  return {curve.name, std::move(p), weight};
}

std::pair<std::string, double> parseMixEntry(const std::string& text) {
  const auto colon = text.rfind(':');
  std::string name = colon == std::string::npos ? text : text.substr(0, colon);
  double weight = 1.0;
  if (colon != std::string::npos) {
    const std::string w = text.substr(colon + 1);
    char* end = nullptr;
    weight = std::strtod(w.c_str(), &end);
    if (w.empty() || *end != '\0' || !(std::isfinite(weight) && weight > 0))
      throw InputError("curve \"" + text + "\": the weight after the colon must be a positive number");
  }
  if (name.empty()) throw InputError("curve \"" + text + "\": the name is empty");
  return {name, weight};
}

std::vector<PackShape> packShapesByName(const CurveLibrary& library,
                                        const std::vector<std::pair<std::string, double>>& mix, int presetVertices) {
  std::vector<PackShape> shapes;
  for (const auto& [name, weight] : mix) {
    const LibraryCurve* found = nullptr;
    for (const LibraryCurve& c : library.curves)
      if (lower(c.name) == lower(name)) { found = &c; break; }
    if (found) {
      shapes.push_back(packShapeFromLibrary(*found, weight));
      continue;
    }
    bool preset = false;
    for (const std::string& p : presetNames())
      if (lower(p) == lower(name)) {
        shapes.push_back(packShapeFromLibrary(makePreset(p), weight, presetVertices));
        preset = true;
        break;
      }
    if (preset) continue;
    std::string known;
    for (const LibraryCurve& c : library.curves) known += (known.empty() ? "" : ", ") + c.name;
    for (const std::string& p : presetNames()) known += (known.empty() ? "" : ", ") + p;
    throw InputError("unknown curve \"" + name + "\"" +
                     (library.empty() ? std::string(" (the project's library is empty)") : std::string()) +
                     "; known curves: " + known);
  }
  return shapes;
}

PackShape circleShape(int vertices) { return {"Circle", regularPolygon(vertices), 1.0}; }

std::vector<int> assignShapes(std::span<const PackShape> shapes, int count, std::uint64_t seed) {
  if (shapes.empty()) throw InputError("packing needs at least one kind of curve");
  double total = 0;
  for (const PackShape& s : shapes) {
    if (!(std::isfinite(s.weight) && s.weight > 0))
      throw InputError("the weight of curve \"" + s.name + "\" must be a positive number");
    total += s.weight;
  }
  const std::size_t n = shapes.size();
  std::vector<int> counts(n);
  std::vector<double> remainder(n);
  int given = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double exact = count * shapes[i].weight / total;
    counts[i] = int(std::floor(exact));
    remainder[i] = exact - counts[i];
    given += counts[i];
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return remainder[a] > remainder[b]; });
  for (std::size_t k = 0; given < count; k = (k + 1) % n, ++given) ++counts[order[k]];

  std::vector<int> kinds;
  for (std::size_t i = 0; i < n; ++i) kinds.insert(kinds.end(), counts[i], int(i));
  SeededRandom random(seed ^ 0x5eedc0deull);
  for (std::size_t i = kinds.size(); i > 1; --i) std::swap(kinds[i - 1], kinds[random.below(i)]);  // Fisher-Yates
  return kinds;
}

PackOrientation packOrientationFromName(const std::string& name) {
  const std::string n = lower(name);
  if (n == "fixed") return PackOrientation::Fixed;
  if (n == "random") return PackOrientation::Random;
  if (n == "curvature") return PackOrientation::Curvature;
  throw InputError("unknown orientation \"" + name + "\": use random, fixed or curvature");
}

const char* packOrientationName(PackOrientation o) {
  switch (o) {
    case PackOrientation::Fixed: return "fixed";
    case PackOrientation::Random: return "random";
    case PackOrientation::Curvature: return "curvature";
  }
  return "fixed";
}

std::pair<Eigen::Vector3d, double> principalDirection(const LimitSurface& surface, const SurfacePoint& p) {
  const SurfaceEval e = surface.evaluate(p);
  Eigen::Matrix2d first, second;
  first << e.xu.dot(e.xu), e.xu.dot(e.xv), e.xu.dot(e.xv), e.xv.dot(e.xv);
  second << e.xuu.dot(e.normal), e.xuv.dot(e.normal), e.xuv.dot(e.normal), e.xvv.dot(e.normal);
  // II a = k I a: the principal curvatures k and directions a (in the (u, v) basis).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> solver(second, first);
  const Eigen::Vector2d k = solver.eigenvalues();
  const int big = std::abs(k[1]) >= std::abs(k[0]) ? 1 : 0;
  if (!(std::abs(k[1] - k[0]) > kUmbilicShare * std::abs(k[big]))) return {Eigen::Vector3d::Zero(), k[big]};
  const Eigen::Vector2d a = solver.eigenvectors().col(big);
  return {(a[0] * e.xu + a[1] * e.xv).normalized(), k[big]};
}

Eigen::Vector3d packDirection(const LimitSurface& surface, const SurfacePoint& p, PackOrientation orientation,
                              const Eigen::Vector3d& fixed, double angle) {
  const Eigen::Vector3d n = surface.evaluate(p).normal;
  if (orientation == PackOrientation::Curvature) {
    const Eigen::Vector3d d = principalDirection(surface, p).first;
    if (d.squaredNorm() > 0) return d;
  }
  Eigen::Vector3d f = fixed.normalized();
  if (!(std::abs(f.dot(n)) < kNearNormalCosine)) {
    int axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    f = Eigen::Vector3d::Unit(axis);
  }
  Eigen::Vector3d d = (f - f.dot(n) * n).normalized();
  if (orientation == PackOrientation::Random) d = Eigen::AngleAxisd(angle, n) * d;
  return d;
}

}  // namespace cw::core
