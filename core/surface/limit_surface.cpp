// LimitSurface: construction on OpenSubdiv Far and point evaluation.
//
// Why Far (adaptive PatchTable + PatchMap) and not Bfr. Both were measured on the bunny at
// isolation / approximation level 6. Bfr::Surface is exact at the vertices and continuous
// across edges, but around irregular vertices its derivatives are wrong: central differences
// disagree with its first derivatives by 5e-2 (Gregory triangles, see below) and with its
// second derivatives by more than 100% (the sign error in rotated sub-triangles, which Bfr
// gives no way to repair because it does not say which sub-triangle a point falls in). Far
// exposes the patch type and parameterisation of every sub-patch, so both can be repaired
// here. It is also faster: PatchMap lookup plus box-spline patches kept in Bezier form
// (bezier_triangle.h) evaluate random points of the bunny about three times as fast as Bfr's
// per-face Surface objects (tests/benchmarks/limit_surface_bench.cpp keeps the comparison).
//
// End caps. Adaptive refinement isolates each irregular vertex down to `isolationLevel`; the
// last sub-triangle at the vertex needs an end-cap patch. B-spline end caps have exact
// derivatives but each face's cap is its own approximation: the caps of two faces differ along
// their shared edge by up to 2e-7 of the mesh size, and even at the vertex itself. Gregory
// triangle end caps interpolate shared boundary curves (continuous to rounding across edges,
// exact Loop limit positions at vertices), but OpenSubdiv differentiates their rational
// interior weights as constants, so their derivatives are wrong by up to 1e-2. We use Gregory
// end caps with our own exact basis (gregory_triangle.cpp), which gives both.
//
// Other OpenSubdiv 3.5 defects repaired here: the PatchTable's ComputeLocalPointValues uses the
// float stencils even at double precision (we apply the double end-cap stencils to the refined
// points ourselves, and build double stencils over the control vertices for basisWeights),
// end-cap stencils are renormalised to sum to 1 (the B-spline end-cap
// conversion matrix is not affine; renormalising costs nothing and keeps any end-cap type
// translation invariant), and the second-derivative weights of box-spline patches have the
// wrong sign in rotated sub-triangles (repaired in patchWeights; evaluation in Bezier form
// applies its own chain rule).
#include "core/surface/limit_surface_impl.h"

#include "core/mesh/mesh_validation.h"
#include "core/surface/bezier_triangle.h"
#include "core/surface/gregory_triangle.h"
#include "core/util/input_error.h"

#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace cw::core {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// Rounding slack for barycentric coordinates computed by callers (e.g. 1 - u - v).
constexpr double kBarycentricSlack = 1e-12;

std::string describe(const SurfacePoint& p) {
  std::ostringstream s;
  s.precision(12);
  s << "(face " << p.face << ", u " << p.u << ", v " << p.v << ")";
  return s.str();
}

std::unique_ptr<Far::TopologyRefiner> makeRefiner(const ControlMesh& mesh) {
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  const std::vector<int> vertsPerFace(mesh.faceCount(), 3);
  Far::TopologyDescriptor desc;
  desc.numVertices = mesh.vertexCount();
  desc.numFaces = mesh.faceCount();
  desc.numVertsPerFace = vertsPerFace.data();
  desc.vertIndicesPerFace = mesh.faces.data();  // row-major: three indices per face
  Sdc::Options sdc;
  // Boundary edges are creases, boundary vertices smooth: the rule OpenMesh's LoopT uses too.
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, sdc)));
  if (!refiner) throw InputError("OpenSubdiv rejected the control mesh's topology");
  return refiner;
}

/** A point for OpenSubdiv's primvar refinement. */
struct RefinedPoint {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  void Clear(void* = nullptr) { x.setZero(); }
  void AddWithWeight(const RefinedPoint& p, double w) { x += w * p.x; }
};

/** Every patch point's position (relative to the origin): the control vertices, the refined
 *  vertices level by level, then the end-cap points from their stencils over those. Refining
 *  the points themselves costs a fraction of factorising stencils over the control vertices
 *  first (bunny: about 40% of the whole construction), which only basisWeights needs. */
std::vector<Eigen::Vector3d> patchPointPositions(const LimitSurface::Impl& s, const Far::TopologyRefiner& refiner) {
  const int n = s.mesh.vertexCount();
  std::vector<RefinedPoint> refined(static_cast<std::size_t>(refiner.GetNumVerticesTotal()));
  for (int i = 0; i < n; ++i) refined[static_cast<std::size_t>(i)].x = s.mesh.vertices.row(i).transpose() - s.origin;
  Far::PrimvarRefinerReal<double> primvar(refiner);
  RefinedPoint* src = refined.data();
  for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
    RefinedPoint* dst = src + refiner.GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  std::vector<Eigen::Vector3d> points(refined.size() + static_cast<std::size_t>(s.patchTable->GetNumLocalPoints()));
  for (std::size_t i = 0; i < refined.size(); ++i) points[i] = refined[i].x;
  const Far::StencilTableReal<double>* local = s.patchTable->GetLocalPointStencilTable<double>();
  for (int r = 0; local && r < local->GetNumStencils(); ++r) {
    // Renormalised to sum to 1, as the control-vertex stencils are (see buildControlStencils).
    const Far::StencilReal<double> st = local->GetStencil(r);
    double sum = 0;
    for (int k = 0; k < st.GetSize(); ++k) sum += st.GetWeights()[k];
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < st.GetSize(); ++k)
      p += (st.GetWeights()[k] / sum) * points[static_cast<std::size_t>(st.GetVertexIndices()[k])];
    points[refined.size() + static_cast<std::size_t>(r)] = p;
  }
  return points;
}

}  // namespace

void LimitSurface::Impl::buildControlStencils() const {
  // Stencils of every patch point over the control vertices, in double precision: the
  // PatchTable's own ComputeLocalPointValues silently uses its float table.
  Far::StencilTableFactoryReal<double>::Options so;
  so.generateOffsets = true;
  so.generateIntermediateLevels = true;
  so.factorizeIntermediateLevels = true;
  std::unique_ptr<const Far::StencilTableReal<double>> refined(
      Far::StencilTableFactoryReal<double>::Create(*refiner, so));
  std::unique_ptr<const Far::StencilTableReal<double>> combined;
  const Far::StencilTableReal<double>* local = patchTable->GetLocalPointStencilTable<double>();
  if (local && local->GetNumStencils() > 0)
    combined.reset(Far::StencilTableFactoryReal<double>::AppendLocalPointStencilTable(
        *refiner, refined.get(), local, true));
  const Far::StencilTableReal<double>& stencils = combined ? *combined : *refined;

  const int n = mesh.vertexCount();
  const int rows = stencils.GetNumStencils();
  if (n + rows != refiner->GetNumVerticesTotal() + patchTable->GetNumLocalPoints())
    throw std::logic_error("OpenSubdiv stencil table does not cover every patch point");
  stencilOffsets.resize(rows + 1);
  stencilOffsets[0] = 0;
  for (int r = 0; r < rows; ++r) stencilOffsets[r + 1] = stencilOffsets[r] + stencils.GetSizes()[r];
  stencilIndices.assign(stencils.GetControlIndices().begin(), stencils.GetControlIndices().begin() + stencilOffsets[rows]);
  stencilWeights.assign(stencils.GetWeights().begin(), stencils.GetWeights().begin() + stencilOffsets[rows]);
  // Every row must be an affine combination, or the surface does not move rigidly with the
  // mesh. Gregory end-cap rows sum to 1 to rounding; OpenSubdiv's B-spline end-cap rows are off
  // by 2e-6, so renormalise whatever the end-cap type.
  for (int r = 0; r < rows; ++r) {
    double sum = 0;
    for (int k = stencilOffsets[r]; k < stencilOffsets[r + 1]; ++k) sum += stencilWeights[k];
    for (int k = stencilOffsets[r]; k < stencilOffsets[r + 1]; ++k) stencilWeights[k] /= sum;
  }
}

LimitSurface::LimitSurface(const ControlMesh& mesh) : LimitSurface(mesh, Options{}) {}

LimitSurface::LimitSurface(const ControlMesh& mesh, const Options& options)
    : impl_(std::make_unique<Impl>()) {
  validateControlMesh(mesh);
  if (options.isolationLevel < 1 || options.isolationLevel > 10)
    throw InputError("the isolation level must be between 1 and 10, not " +
                     std::to_string(options.isolationLevel));
  Impl& s = *impl_;
  s.mesh = mesh;
  s.adjacency = computeFaceAdjacency(mesh);
  s.vertexFaces.assign(mesh.vertexCount(), {});
  for (int f = 0; f < mesh.faceCount(); ++f)
    for (int i = 0; i < 3; ++i) s.vertexFaces[mesh.faces(f, i)].push_back(f);
  const Eigen::Vector3d lo = mesh.vertices.colwise().minCoeff(), hi = mesh.vertices.colwise().maxCoeff();
  s.scale = (hi - lo).norm() > 0 ? (hi - lo).norm() : 1.0;
  s.origin = 0.5 * (lo + hi);

  std::unique_ptr<Far::TopologyRefiner> refiner = makeRefiner(mesh);
  Far::PatchTableFactory::Options po(options.isolationLevel);
  po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);  // see the top of the file
  po.shareEndCapPatchPoints = true;  // shared edge points make neighbouring caps meet exactly
  po.SetPatchPrecision<double>();
  po.generateVaryingTables = false;
  po.useInfSharpPatch = true;  // creases, when they come, stay exact patches
  refiner->RefineAdaptive(po.GetRefineAdaptiveOptions());
  s.patchTable.reset(Far::PatchTableFactory::Create(*refiner, po));
  s.patchMap = std::make_unique<Far::PatchMap>(*s.patchTable);

  const std::vector<Eigen::Vector3d> points = patchPointPositions(s, *refiner);
  s.refiner = std::move(refiner);  // kept for the control-vertex stencils, built when first asked

  const Far::PatchTable& table = *s.patchTable;
  s.patches.reserve(table.GetNumPatchesTotal());
  s.patchData.reserve(static_cast<std::size_t>(table.GetNumPatchesTotal()) * kPatchStride);
  // Box-spline points to Bezier points, one matrix per boundary mask (the normalised basis
  // depends on nothing else), found by sampling OpenSubdiv's basis on the Bezier lattice.
  std::array<std::optional<Eigen::Matrix<double, detail::kBezierPoints, 12>>, 32> toBezier;
  for (int a = 0; a < table.GetNumPatchArrays(); ++a) {
    const Far::PatchDescriptor::Type type = table.GetPatchArrayDescriptor(a).GetType();
    if (type != Far::PatchDescriptor::LOOP && type != Far::PatchDescriptor::GREGORY_TRIANGLE)
      throw std::logic_error("unexpected OpenSubdiv patch type for a Loop mesh");
    const bool gregory = type == Far::PatchDescriptor::GREGORY_TRIANGLE;
    for (int i = 0; i < table.GetNumPatches(a); ++i) {
      const Far::ConstIndexArray cv = table.GetPatchVertices(a, i);
      if (cv.size() > kMaxPatchPoints || (!gregory && cv.size() != 12))
        throw std::logic_error("limit patch has an unexpected number of points");
      const Far::PatchTable::PatchHandle handle{a, static_cast<int>(s.patches.size()), i * cv.size()};
      const Far::PatchParam param = table.GetPatchParam(a, i);
      s.patches.push_back({param, static_cast<int>(s.patchPointIndex.size()), static_cast<std::uint8_t>(cv.size()),
                           gregory});
      s.handles.push_back(handle);
      for (int k = 0; k < cv.size(); ++k) s.patchPointIndex.push_back(cv[k]);
      s.patchData.resize(s.patches.size() * kPatchStride, Eigen::Vector3d::Zero());
      Eigen::Vector3d* data = &s.patchData[(s.patches.size() - 1) * kPatchStride];
      if (gregory) {
        for (int k = 0; k < cv.size(); ++k) data[k] = points[cv[k]];
        continue;
      }
      auto& m = toBezier[param.GetBoundary()];  // 5 bits: edge or vertex boundaries
      if (!m) {
        Eigen::Matrix<double, detail::kBezierPoints, 12> values;
        const auto lattice = detail::bezierLattice();
        for (int q = 0; q < detail::kBezierPoints; ++q) {
          double u = lattice[q].x(), v = lattice[q].y();
          param.UnnormalizeTriangle(u, v);
          std::array<double, kMaxPatchPoints> w;
          table.EvaluateBasis(handle, u, v, w.data());
          for (int k = 0; k < 12; ++k) values(q, k) = w[k];
        }
        m = detail::bernsteinLatticeInverse() * values;
      }
      for (int q = 0; q < detail::kBezierPoints; ++q) {
        data[q].setZero();
        for (int k = 0; k < 12; ++k) data[q] += (*m)(q, k) * points[cv[k]];
      }
    }
  }
  // Faces with a single (depth 0) patch skip the PatchMap quadtree.
  s.facePatch.assign(mesh.faceCount(), -1);
  for (std::size_t i = 0; i < s.patches.size(); ++i)
    if (s.patches[i].param.GetDepth() == 0) s.facePatch[s.patches[i].param.GetFaceId()] = static_cast<int>(i);
}

LimitSurface::~LimitSurface() = default;
LimitSurface::LimitSurface(LimitSurface&&) noexcept = default;
LimitSurface& LimitSurface::operator=(LimitSurface&&) noexcept = default;

const ControlMesh& LimitSurface::controlMesh() const { return impl_->mesh; }
const FaceAdjacency& LimitSurface::adjacency() const { return impl_->adjacency; }
int LimitSurface::faceCount() const { return impl_->mesh.faceCount(); }
double LimitSurface::scale() const { return impl_->scale; }

SurfacePoint LimitSurface::checkedPoint(const SurfacePoint& p) const {
  if (p.face < 0 || p.face >= faceCount())
    throw InputError("surface point " + describe(p) + ": face index out of range (the mesh has " +
                     std::to_string(faceCount()) + " faces)");
  if (!std::isfinite(p.u) || !std::isfinite(p.v))
    throw InputError("surface point " + describe(p) + " has a non-finite coordinate");
  if (p.u < -kBarycentricSlack || p.v < -kBarycentricSlack || p.u + p.v > 1 + kBarycentricSlack)
    throw InputError("surface point " + describe(p) +
                     " lies outside its triangle (u >= 0, v >= 0 and u + v <= 1 are required)");
  SurfacePoint q = p;
  q.u = std::clamp(q.u, 0.0, 1.0);
  q.v = std::clamp(q.v, 0.0, 1.0 - q.u);
  return q;
}

int LimitSurface::Impl::findPatch(const SurfacePoint& p) const {
  if (const int only = facePatch[p.face]; only >= 0) return only;
  const Far::PatchTable::PatchHandle* h = patchMap->FindPatch(p.face, p.u, p.v);
  if (!h) throw std::logic_error("no limit patch for surface point " + describe(p));
  return h->patchIndex;
}

void LimitSurface::Impl::patchWeights(const SurfacePoint& p, PatchWeights& out, int patchIndex) const {
  if (patchIndex < 0) patchIndex = findPatch(p);
  const PatchRecord& patch = patches[patchIndex];
  out.patch = patchIndex;
  out.count = patch.count;
  if (patch.gregory) {
    double s = p.u, t = p.v;
    patch.param.NormalizeTriangle(s, t);
    detail::gregoryTriangleBasis(s, t, out.w.data(), out.wu.data(), out.wv.data(), out.wuu.data(),
                                 out.wuv.data(), out.wvv.data());
    // Chain rule for the sub-triangle's scale 2^-depth (and its flip when rotated).
    const double d1 =
        (patch.param.IsTriangleRotated() ? -1.0 : 1.0) * static_cast<double>(1 << patch.param.GetDepth());
    const double d2 = d1 * d1;
    for (int i = 0; i < patch.count; ++i) {
      out.wu[i] *= d1, out.wv[i] *= d1;
      out.wuu[i] *= d2, out.wuv[i] *= d2, out.wvv[i] *= d2;
    }
    return;
  }
  patchTable->EvaluateBasis(handles[patchIndex], p.u, p.v, out.w.data(), out.wu.data(), out.wv.data(), out.wuu.data(),
                            out.wuv.data(), out.wvv.data());
  // OpenSubdiv 3.5 scales second-derivative weights by -4^depth in rotated (middle)
  // sub-triangles instead of (-2^depth)^2; first derivatives are right.
  if (patch.param.IsTriangleRotated())
    for (int i = 0; i < patch.count; ++i) {
      out.wuu[i] = -out.wuu[i];
      out.wuv[i] = -out.wuv[i];
      out.wvv[i] = -out.wvv[i];
    }
}

void LimitSurface::Impl::evaluateChecked(const SurfacePoint& p, SurfaceEval& e, int patchIndex) const {
  if (patchIndex < 0) patchIndex = findPatch(p);
  const PatchRecord& patch = patches[patchIndex];
  if (!patch.gregory) {
    double s = p.u, t = p.v;
    patch.param.NormalizeTriangle(s, t);
    detail::BezierDerivatives b;
    detail::evaluateQuarticBezier(data(patchIndex), s, t, b);
    // Chain rule for the sub-triangle's scale 2^-depth (and its flip when rotated).
    const double d1 =
        (patch.param.IsTriangleRotated() ? -1.0 : 1.0) * static_cast<double>(1 << patch.param.GetDepth());
    const double d2 = d1 * d1;
    e.x = origin + b.x;
    e.xu = d1 * b.xs, e.xv = d1 * b.xt;
    e.xuu = d2 * b.xss, e.xuv = d2 * b.xst, e.xvv = d2 * b.xtt;
  } else {
    PatchWeights pw;
    patchWeights(p, pw, patchIndex);
    e.x = origin;
    e.xu.setZero();
    e.xv.setZero();
    e.xuu.setZero();
    e.xuv.setZero();
    e.xvv.setZero();
    const Eigen::Vector3d* points = data(patchIndex);
    for (int i = 0; i < pw.count; ++i) {
      const Eigen::Vector3d& c = points[i];
      e.x += pw.w[i] * c;
      e.xu += pw.wu[i] * c;
      e.xv += pw.wv[i] * c;
      e.xuu += pw.wuu[i] * c;
      e.xuv += pw.wuv[i] * c;
      e.xvv += pw.wvv[i] * c;
    }
  }
  const Eigen::Vector3d n = e.xu.cross(e.xv);
  const double len = n.norm();
  if (len > 0 && std::isfinite(len)) {
    e.normal = n / len;
  } else {
    // Degenerate parameterisation (not seen on valid meshes): the control triangle's normal.
    const auto f = mesh.faces.row(p.face);
    const Eigen::Vector3d a = mesh.vertices.row(f[0]), b = mesh.vertices.row(f[1]), c = mesh.vertices.row(f[2]);
    e.normal = (b - a).cross(c - a).normalized();
  }
}

SurfaceEval LimitSurface::evaluate(const SurfacePoint& p) const {
  SurfaceEval e;
  impl_->evaluateChecked(checkedPoint(p), e);
  return e;
}

void LimitSurface::evaluate(std::span<const SurfacePoint> points, std::span<SurfaceEval> out) const {
  if (points.size() != out.size())
    throw InputError("batched evaluation: " + std::to_string(points.size()) + " points but room for " +
                     std::to_string(out.size()) + " results");
  // In blocks: find every block point's patch and prefetch its points first, so that the
  // cache misses of a block (random points touch random patches) overlap.
  constexpr std::size_t kBlock = 16;
  const Impl& s = *impl_;
  std::array<SurfacePoint, kBlock> checked;
  std::array<int, kBlock> patch;
  for (std::size_t begin = 0; begin < points.size(); begin += kBlock) {
    const std::size_t n = std::min(kBlock, points.size() - begin);
    for (std::size_t i = 0; i < n; ++i) {
      checked[i] = checkedPoint(points[begin + i]);
      patch[i] = s.findPatch(checked[i]);
      __builtin_prefetch(&s.patches[patch[i]]);
      const char* block = reinterpret_cast<const char*>(s.data(patch[i]));
      for (std::size_t b = 0; b < kPatchStride * sizeof(Eigen::Vector3d); b += 64) __builtin_prefetch(block + b);
    }
    for (std::size_t i = 0; i < n; ++i) s.evaluateChecked(checked[i], out[begin + i], patch[i]);
  }
}

Eigen::Vector3d LimitSurface::position(const SurfacePoint& p) const {
  const Impl& s = *impl_;
  const SurfacePoint q = checkedPoint(p);
  const int index = s.findPatch(q);
  const PatchRecord& patch = s.patches[index];
  if (!patch.gregory) {
    double u = q.u, v = q.v;
    patch.param.NormalizeTriangle(u, v);
    return s.origin + detail::quarticBezierPosition(s.data(index), u, v);
  }
  PatchWeights pw;
  s.patchWeights(q, pw, index);
  Eigen::Vector3d x = s.origin;
  for (int i = 0; i < pw.count; ++i) x += pw.w[i] * s.data(index)[i];
  return x;
}

BasisWeights LimitSurface::basisWeights(const SurfacePoint& p) const {
  const Impl& s = *impl_;
  std::call_once(s.stencilsOnce, [&s] { s.buildControlStencils(); });
  PatchWeights pw;
  s.patchWeights(checkedPoint(p), pw);
  // Expand each patch point into control vertices, then merge repeats.
  std::vector<std::pair<int, std::array<double, 6>>> terms;
  const int n = s.mesh.vertexCount();
  const int* pointIndex = &s.patchPointIndex[s.patches[pw.patch].firstPoint];
  for (int i = 0; i < pw.count; ++i) {
    const std::array<double, 6> wi{pw.w[i], pw.wu[i], pw.wv[i], pw.wuu[i], pw.wuv[i], pw.wvv[i]};
    const int point = pointIndex[i];
    if (point < n) {
      terms.push_back({point, wi});
      continue;
    }
    const int r = point - n;
    for (int k = s.stencilOffsets[r]; k < s.stencilOffsets[r + 1]; ++k) {
      std::array<double, 6> t = wi;
      for (double& x : t) x *= s.stencilWeights[k];
      terms.push_back({s.stencilIndices[k], t});
    }
  }
  std::sort(terms.begin(), terms.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  BasisWeights out;
  for (const auto& [v, t] : terms) {
    if (out.vertices.empty() || out.vertices.back() != v) {
      out.vertices.push_back(v);
      out.w.push_back(0), out.wu.push_back(0), out.wv.push_back(0);
      out.wuu.push_back(0), out.wuv.push_back(0), out.wvv.push_back(0);
    }
    out.w.back() += t[0], out.wu.back() += t[1], out.wv.back() += t[2];
    out.wuu.back() += t[3], out.wuv.back() += t[4], out.wvv.back() += t[5];
  }
  return out;
}

FieldEval LimitSurface::evaluateField(std::span<const double> perVertex, const SurfacePoint& p) const {
  if (static_cast<int>(perVertex.size()) != impl_->mesh.vertexCount())
    throw InputError("a per-vertex field needs " + std::to_string(impl_->mesh.vertexCount()) +
                     " values, not " + std::to_string(perVertex.size()));
  const BasisWeights b = basisWeights(p);
  FieldEval f;
  for (std::size_t i = 0; i < b.vertices.size(); ++i) {
    const double value = perVertex[b.vertices[i]];
    if (!std::isfinite(value))
      throw InputError("per-vertex field value at vertex " + std::to_string(b.vertices[i]) + " is not finite");
    f.value += b.w[i] * value;
    f.du += b.wu[i] * value;
    f.dv += b.wv[i] * value;
  }
  return f;
}

std::vector<double> LimitSurface::prepareField(std::span<const double> perVertex) const {
  const Impl& s = *impl_;
  const int n = s.mesh.vertexCount();
  if (static_cast<int>(perVertex.size()) != n)
    throw InputError("a per-vertex field needs " + std::to_string(n) + " values, not " + std::to_string(perVertex.size()));
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(perVertex[i]))
      throw InputError("per-vertex field value at vertex " + std::to_string(i) + " is not finite");
  std::call_once(s.stencilsOnce, [&s] { s.buildControlStencils(); });
  const int rows = static_cast<int>(s.stencilOffsets.size()) - 1;
  std::vector<double> out(perVertex.begin(), perVertex.end());
  out.resize(static_cast<std::size_t>(n + rows), 0.0);
  for (int r = 0; r < rows; ++r)
    for (int k = s.stencilOffsets[r]; k < s.stencilOffsets[r + 1]; ++k)
      out[n + r] += s.stencilWeights[k] * perVertex[s.stencilIndices[k]];
  return out;
}

double LimitSurface::evaluatePreparedField(std::span<const double> prepared, const SurfacePoint& p) const {
  const Impl& s = *impl_;
  std::call_once(s.stencilsOnce, [&s] { s.buildControlStencils(); });
  if (prepared.size() != static_cast<std::size_t>(s.mesh.vertexCount()) + s.stencilOffsets.size() - 1)
    throw InputError("a prepared field of " + std::to_string(prepared.size()) + " values is not one of this surface's");
  PatchWeights pw;
  s.patchWeights(checkedPoint(p), pw);
  const int* pointIndex = &s.patchPointIndex[s.patches[pw.patch].firstPoint];
  double value = 0.0;
  for (int i = 0; i < pw.count; ++i) value += pw.w[i] * prepared[pointIndex[i]];
  return value;
}

PatchInfo LimitSurface::patchInfo(const SurfacePoint& p) const {
  const SurfacePoint q = checkedPoint(p);
  const PatchRecord& patch = impl_->patches[impl_->findPatch(q)];
  return {patch.param.GetDepth(), patch.param.IsTriangleRotated(), patch.gregory};
}

}  // namespace cw::core
