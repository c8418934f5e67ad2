#include "core/analogy/mesh_slices.h"

#include "core/util/input_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>

namespace cw::core {
namespace {

/** Consecutive contour points closer than this share of the mesh's size are one point (the
 *  crossings of several edges at a vertex where the field is exactly 0). */
constexpr double kSamePointShare = 1e-12;

Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d other = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(other).normalized();
}

Eigen::Vector3d unitDirection(const Eigen::Vector3d& d, const char* what) {
  if (!d.allFinite() || d.norm() == 0) throw InputError(std::string("the ") + what + " must be a non-zero, finite direction");
  return d.normalized();
}

double meshSize(const ControlMesh& mesh) {
  if (mesh.vertexCount() == 0) return 0;
  return (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
}

Eigen::Vector3d boxCentre(const ControlMesh& mesh) {
  return 0.5 * (mesh.vertices.colwise().maxCoeff() + mesh.vertices.colwise().minCoeff()).transpose();
}

/** The contour's crossings and the faces between them, before they become samples. */
struct Contours {
  struct Crossing { int a, b; double t; Eigen::Vector3d p; };
  std::vector<Crossing> crossings;
  std::vector<std::array<int, 3>> segments;  ///< crossing, crossing, face
  std::vector<std::vector<int>> segmentsAt;  ///< per crossing
};

Contours crossingsOf(const ControlMesh& mesh, const std::vector<double>& field, const std::vector<char>& inRegion) {
  Contours c;
  std::unordered_map<std::uint64_t, int> onEdge;
  const auto crossing = [&](int a, int b) {
    if ((field[a] >= 0) == (field[b] >= 0)) return -1;
    const int lo = std::min(a, b), hi = std::max(a, b);
    const std::uint64_t key = (static_cast<std::uint64_t>(lo) << 32) | static_cast<std::uint32_t>(hi);
    auto [it, fresh] = onEdge.try_emplace(key, static_cast<int>(c.crossings.size()));
    if (fresh) {
      const double t = field[lo] / (field[lo] - field[hi]);
      c.crossings.push_back({lo, hi, t, (1 - t) * mesh.vertices.row(lo).transpose() + t * mesh.vertices.row(hi).transpose()});
      c.segmentsAt.emplace_back();
    }
    return it->second;
  };
  for (int f = 0; f < mesh.faceCount(); ++f) {
    if (!inRegion.empty() && !inRegion[static_cast<std::size_t>(f)]) continue;
    int ends[2], found = 0;
    for (int k = 0; k < 3; ++k)
      if (const int x = crossing(mesh.faces(f, k), mesh.faces(f, (k + 1) % 3)); x >= 0 && found < 2) ends[found++] = x;
    if (found != 2) continue;  // a sign change enters a triangle by one edge and leaves by another
    for (int x : ends) c.segmentsAt[static_cast<std::size_t>(x)].push_back(static_cast<int>(c.segments.size()));
    c.segments.push_back({ends[0], ends[1], f});
  }
  return c;
}

SliceSample sampleAt(const ControlMesh& mesh, const Contours::Crossing& x, int face) {
  SliceSample s{x.p, x.a, x.b, x.t, face, Eigen::Vector3d::Zero()};
  for (int k = 0; k < 3; ++k) {
    if (mesh.faces(face, k) == x.a) s.barycentric[k] = 1 - x.t;
    if (mesh.faces(face, k) == x.b) s.barycentric[k] = x.t;
  }
  return s;
}

/** One chain of segments from crossing `start`, marking them used. */
Slice walk(const ControlMesh& mesh, const Contours& c, int start, std::vector<char>& used) {
  Slice s;
  int at = start, lastFace = -1;
  while (true) {
    int next = -1;
    for (int seg : c.segmentsAt[static_cast<std::size_t>(at)])
      if (!used[static_cast<std::size_t>(seg)]) { next = seg; break; }
    if (next < 0) break;
    used[static_cast<std::size_t>(next)] = 1;
    const auto& seg = c.segments[static_cast<std::size_t>(next)];
    s.samples.push_back(sampleAt(mesh, c.crossings[static_cast<std::size_t>(at)], seg[2]));
    lastFace = seg[2];
    at = seg[0] == at ? seg[1] : seg[0];
  }
  s.closed = at == start;
  if (!s.closed) s.samples.push_back(sampleAt(mesh, c.crossings[static_cast<std::size_t>(at)], lastFace));
  return s;
}

/** Runs of one point (zero-length segments) become their last sample, whose segment leaves the
 *  point; at an open slice's end, the first, whose segment reaches it. */
void mergeRepeatedPoints(Slice& s, double tolerance) {
  std::vector<SliceSample> out;
  for (const SliceSample& x : s.samples) {
    if (!out.empty() && (out.back().position - x.position).norm() <= tolerance) out.back() = x;
    else out.push_back(x);
  }
  if (!s.closed && out.size() >= 2 && s.samples.size() >= 2) {
    // The last sample replaced an earlier one at the same point: keep the face that reaches it.
    std::size_t k = s.samples.size() - 1;
    while (k > 0 && (s.samples[k - 1].position - s.samples.back().position).norm() <= tolerance) --k;
    out.back() = s.samples[k];
  }
  if (s.closed)
    while (out.size() > 1 && (out.back().position - out.front().position).norm() <= tolerance) out.pop_back();
  s.samples = std::move(out);
}

void setPlaneFrame(Slice& s, const Eigen::Vector3d& normal, const Eigen::Vector3d& origin, const Eigen::Vector3d& e1) {
  s.normal = normal;
  s.origin = origin;
  s.e1 = e1;
  s.e2 = normal.cross(e1);
}

std::string describe(const SliceFamily& f, int index) {
  std::ostringstream os;
  const char* kinds[] = {"parallel", "rotating", "silhouette"};
  os << "slice family " << index + 1 << " (" << kinds[static_cast<int>(f.kind)] << " along " << f.direction.x() << ","
     << f.direction.y() << "," << f.direction.z() << ")";
  return os.str();
}

std::vector<Slice> sliceFamily(const ControlMesh& mesh, const SliceFamily& family, int index,
                               const std::vector<char>& faceInRegion) {
  std::vector<Slice> out;
  std::vector<double> field(static_cast<std::size_t>(mesh.vertexCount()));
  if (family.kind == SliceFamilyKind::Silhouette) {
    const Eigen::Vector3d d = unitDirection(family.direction, "view direction");
    const std::vector<Eigen::Vector3d> normals = vertexNormals(mesh);
    for (std::size_t v = 0; v < field.size(); ++v) field[v] = normals[v].dot(d);
    for (Slice& s : contoursOf(mesh, field, faceInRegion)) {
      setPlaneFrame(s, -d, boxCentre(mesh), anyPerpendicular(d));
      out.push_back(std::move(s));
    }
  } else {
    const Eigen::Vector3d axis = family.direction.normalized();
    for (const SlicePlane& plane : slicePlanes(mesh, family)) {
      for (std::size_t v = 0; v < field.size(); ++v)
        field[v] = plane.normal.dot(mesh.vertices.row(static_cast<Eigen::Index>(v)).transpose()) - plane.offset;
      const Eigen::Vector3d e1 = family.kind == SliceFamilyKind::Rotating ? axis : anyPerpendicular(plane.normal);
      for (Slice& s : contoursOf(mesh, field, faceInRegion)) {
        setPlaneFrame(s, plane.normal, plane.normal * plane.offset, e1);
        out.push_back(std::move(s));
      }
    }
  }
  for (Slice& s : out) s.family = index;
  return out;
}

Eigen::Vector3d parseDirection(const std::string& text, const std::string& whole) {
  if (text == "x") return Eigen::Vector3d::UnitX();
  if (text == "y") return Eigen::Vector3d::UnitY();
  if (text == "z") return Eigen::Vector3d::UnitZ();
  std::istringstream in(text);
  Eigen::Vector3d d;
  char c1 = 0, c2 = 0;
  if (!(in >> d.x() >> c1 >> d.y() >> c2 >> d.z()) || c1 != ',' || c2 != ',' || !in.eof())
    throw InputError("\"" + whole + "\": the direction \"" + text + "\" must be x, y, z or three numbers a,b,c");
  return unitDirection(d, "slice direction");
}

}  // namespace

SliceFamily parseSliceFamily(const std::string& text) {
  std::vector<std::string> parts;
  std::istringstream in(text);
  for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
  SliceFamily f;
  const bool silhouette = !parts.empty() && parts[0] == "silhouette";
  if (parts.empty() || (parts[0] != "parallel" && parts[0] != "rotating" && !silhouette) ||
      parts.size() != (silhouette ? 2u : 3u))
    throw InputError("\"" + text + "\" is not a slice family: use parallel:DIR:COUNT, rotating:AXIS:COUNT or silhouette:DIR");
  f.kind = silhouette ? SliceFamilyKind::Silhouette : parts[0] == "parallel" ? SliceFamilyKind::Parallel : SliceFamilyKind::Rotating;
  f.direction = parseDirection(parts[1], text);
  if (!silhouette && parts[0] == "parallel" && parts[2].rfind("every=", 0) == 0) {
    std::size_t used = 0;
    const std::string number = parts[2].substr(6);
    try { f.spacing = std::stod(number, &used); } catch (const std::exception&) { used = 0; }
    if (used != number.size() || !(f.spacing > 0) || !std::isfinite(f.spacing))
      throw InputError("\"" + text + "\": the plane spacing \"" + number + "\" must be a positive number");
  } else if (!silhouette) {
    std::size_t used = 0;
    int count = 0;
    try { count = std::stoi(parts[2], &used); } catch (const std::exception&) { used = 0; }
    if (used != parts[2].size() || count < 1)
      throw InputError("\"" + text + "\": the plane count \"" + parts[2] + "\" must be a whole number of at least 1");
    f.count = count;
  }
  return f;
}

std::vector<SlicePlane> slicePlanes(const ControlMesh& mesh, const SliceFamily& family) {
  if (family.kind == SliceFamilyKind::Silhouette) throw InputError("a silhouette family has no planes");
  if (family.count < 1) throw InputError("a slice family needs at least one plane");
  if (family.count > kMaxSlicePlanes)
    throw InputError("a slice family has at most " + std::to_string(kMaxSlicePlanes) + " planes, not " + std::to_string(family.count));
  const Eigen::Vector3d d = unitDirection(family.direction, family.kind == SliceFamilyKind::Rotating ? "rotation axis" : "slice direction");
  std::vector<SlicePlane> planes;
  if (family.kind == SliceFamilyKind::Parallel) {
    const Eigen::VectorXd along = mesh.vertices * d;
    const double lo = along.minCoeff(), hi = along.maxCoeff();
    if (family.spacing > 0) {
      if (!std::isfinite(family.spacing) || (hi - lo) / family.spacing > kMaxSlicePlanes)
        throw InputError("a plane spacing of " + std::to_string(family.spacing) + " gives more than " +
                         std::to_string(kMaxSlicePlanes) + " planes");
      const int count = static_cast<int>(std::ceil((hi - lo) / family.spacing - 0.5));  // planes strictly inside
      if (count < 1)
        throw InputError("a plane spacing of " + std::to_string(family.spacing) + " is larger than the mesh (" +
                         std::to_string(hi - lo) + " across)");
      for (int k = 0; k < count; ++k) planes.push_back({d, lo + (k + 0.5) * family.spacing});
      return planes;
    }
    for (int k = 0; k < family.count; ++k) planes.push_back({d, lo + (k + 0.5) / family.count * (hi - lo)});
    return planes;
  }
  const Eigen::Vector3d c = family.centre.allFinite() ? family.centre : boxCentre(mesh);
  const Eigen::Vector3d p = anyPerpendicular(d), q = d.cross(p);
  for (int k = 0; k < family.count; ++k) {
    const double angle = std::numbers::pi * k / family.count;
    const Eigen::Vector3d n = std::cos(angle) * p + std::sin(angle) * q;
    planes.push_back({n, n.dot(c)});
  }
  return planes;
}

std::vector<Eigen::Vector3d> vertexNormals(const ControlMesh& mesh) {
  std::vector<Eigen::Vector3d> n(static_cast<std::size_t>(mesh.vertexCount()), Eigen::Vector3d::Zero());
  for (int f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d x0 = mesh.vertices.row(mesh.faces(f, 0)), x1 = mesh.vertices.row(mesh.faces(f, 1)),
                          x2 = mesh.vertices.row(mesh.faces(f, 2));
    const Eigen::Vector3d areaNormal = (x1 - x0).cross(x2 - x0);  // twice the area, outward
    for (int k = 0; k < 3; ++k) n[static_cast<std::size_t>(mesh.faces(f, k))] += areaNormal;
  }
  for (Eigen::Vector3d& v : n)
    if (v.norm() > 0) v.normalize();
  return n;
}

std::vector<Slice> contoursOf(const ControlMesh& mesh, const std::vector<double>& field,
                              const std::vector<char>& faceInRegion) {
  if (field.size() != static_cast<std::size_t>(mesh.vertexCount())) throw InputError("the field must have one value per vertex");
  const Contours c = crossingsOf(mesh, field, faceInRegion);
  std::vector<char> used(c.segments.size(), 0);
  std::vector<Slice> out;
  const double tolerance = kSamePointShare * meshSize(mesh);
  const auto add = [&](int start) {
    Slice s = walk(mesh, c, start, used);
    mergeRepeatedPoints(s, tolerance);
    if (s.samples.size() >= 2) out.push_back(std::move(s));
  };
  for (std::size_t x = 0; x < c.crossings.size(); ++x)  // open chains start at their ends
    if (c.segmentsAt[x].size() == 1 && !used[static_cast<std::size_t>(c.segmentsAt[x][0])]) add(static_cast<int>(x));
  for (std::size_t seg = 0; seg < c.segments.size(); ++seg)
    if (!used[seg]) add(c.segments[seg][0]);
  return out;
}

std::vector<Slice> sliceMesh(const ControlMesh& mesh, const std::vector<SliceFamily>& families,
                             const std::vector<char>& vertexInRegion) {
  if (families.empty()) throw InputError("no slice family given");
  if (!vertexInRegion.empty() && vertexInRegion.size() != static_cast<std::size_t>(mesh.vertexCount()))
    throw InputError("the region has " + std::to_string(vertexInRegion.size()) + " vertex flags for a mesh of " +
                     std::to_string(mesh.vertexCount()) + " vertices");
  std::vector<char> faceInRegion;
  if (!vertexInRegion.empty()) {
    faceInRegion.assign(static_cast<std::size_t>(mesh.faceCount()), 0);
    for (int f = 0; f < mesh.faceCount(); ++f)
      faceInRegion[static_cast<std::size_t>(f)] = vertexInRegion[static_cast<std::size_t>(mesh.faces(f, 0))] &&
                                                  vertexInRegion[static_cast<std::size_t>(mesh.faces(f, 1))] &&
                                                  vertexInRegion[static_cast<std::size_t>(mesh.faces(f, 2))];
  }
  std::vector<Slice> all;
  for (std::size_t i = 0; i < families.size(); ++i) {
    std::vector<Slice> some = sliceFamily(mesh, families[i], static_cast<int>(i), faceInRegion);
    if (some.empty())
      throw InputError(describe(families[i], static_cast<int>(i)) + (vertexInRegion.empty() ? " misses the mesh" : " misses the region"));
    for (Slice& s : some) all.push_back(std::move(s));
  }
  return all;
}

std::vector<Eigen::Vector3d> slicePositions(const Slice& slice) {
  std::vector<Eigen::Vector3d> out;
  for (const SliceSample& s : slice.samples) out.push_back(s.position);
  return out;
}

}  // namespace cw::core
