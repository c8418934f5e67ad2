#pragma once
// Internal to core/surface: the evaluator's state, shared by the .cpp files that implement
// LimitSurface. OpenSubdiv types appear here, so no public header includes this one.
#include "core/surface/limit_surface.h"

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/topologyRefiner.h>

#include <array>
#include <cstdint>
#include <mutex>

namespace cw::core {

struct SurfaceLocator;  // CGAL AABB tree over a tessellation, closest_point.cpp

/** Weights of the (at most kMaxPatchPoints) points of one patch at one parameter value. */
constexpr int kMaxPatchPoints = 20;
struct PatchWeights {
  int patch = -1;  // index into LimitSurface::Impl::patches
  int count = 0;
  std::array<double, kMaxPatchPoints> w, wu, wv, wuu, wuv, wvv;
};

/** One patch. Its geometry is stored contiguously at patchData[index * kPatchStride], so that
 *  an evaluation reads one block of memory (which batched evaluation prefetches) instead of
 *  gathering points from all over the mesh: 15 quartic Bezier points for a box-spline patch,
 *  the positions of its 18 points for a Gregory triangle. */
constexpr int kPatchStride = 18;
struct PatchRecord {
  OpenSubdiv::Far::PatchParam param;
  int firstPoint = 0;  // into patchPointIndex
  std::uint8_t count = 0;  // patch points
  bool gregory = false;
};

struct LimitSurface::Impl {
  ControlMesh mesh;
  FaceAdjacency adjacency;
  std::vector<std::vector<int>> vertexFaces;  // faces around each control vertex
  double scale = 1.0;

  std::unique_ptr<const OpenSubdiv::Far::PatchTable> patchTable;
  std::unique_ptr<const OpenSubdiv::Far::PatchMap> patchMap;
  // Patch points are the control vertices, then refined vertices and end-cap points, whose
  // positions come from refining the control vertices and the end-cap stencils over the
  // refined ones (each renormalised to sum to 1). Positions are stored relative to
  // `origin` (the bounding-box centre) so that a mesh far from the world origin loses no
  // precision in the derivatives, whose weights are large and of both signs.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<PatchRecord> patches;        // by OpenSubdiv's absolute patch index
  std::vector<OpenSubdiv::Far::PatchTable::PatchHandle> handles;  // the same
  std::vector<int> facePatch;              // a face's only patch, or -1 if it has several
  std::vector<Eigen::Vector3d> patchData;  // per patch, relative to origin (see PatchRecord)
  std::vector<int> patchPointIndex;        // each patch's points as patch point indices

  const Eigen::Vector3d* data(int patch) const { return &patchData[static_cast<std::size_t>(patch) * kPatchStride]; }
  // Each patch point beyond the control vertices as a stencil over them, built on the first
  // basisWeights (buildControlStencils, from the kept refiner): nothing else needs them.
  std::unique_ptr<const OpenSubdiv::Far::TopologyRefiner> refiner;
  mutable std::once_flag stencilsOnce;
  mutable std::vector<int> stencilOffsets;  // size rows + 1
  mutable std::vector<int> stencilIndices;
  mutable std::vector<double> stencilWeights;
  void buildControlStencils() const;

  static constexpr int kTessellationLevels = 9;  // 0..8, as tessellate() takes them
  mutable std::array<std::once_flag, kTessellationLevels> tessellationOnce;
  mutable std::array<std::shared_ptr<const LimitTessellation>, kTessellationLevels> tessellations;
  mutable std::mutex tessellationMutex;  // guards tessellations (hasSharedTessellation reads them)
  mutable std::once_flag locatorOnce;
  mutable std::shared_ptr<const SurfaceLocator> locator;

  /** Index of the patch holding an already checked point. */
  int findPatch(const SurfacePoint& p) const;
  /** Basis weights at an already checked point of patch `patch` (default: find it). */
  void patchWeights(const SurfacePoint& p, PatchWeights& out, int patch = -1) const;
  void evaluateChecked(const SurfacePoint& p, SurfaceEval& out, int patch = -1) const;
  const SurfaceLocator& surfaceLocator(const LimitSurface& owner) const;
};

/** The 3 x 2 Jacobian [x_u x_v] of an evaluation. */
inline Eigen::Matrix<double, 3, 2> jacobian(const SurfaceEval& e) {
  Eigen::Matrix<double, 3, 2> j;
  j << e.xu, e.xv;
  return j;
}

}  // namespace cw::core
