#pragma once
// Internal to core/surface: the evaluator's state, shared by the .cpp files that implement
// LimitSurface. OpenSubdiv types appear here, so no public header includes this one.
#include "core/surface/limit_surface.h"

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>

#include <array>
#include <mutex>

namespace cw::core {

struct SurfaceLocator;  // CGAL AABB tree over a tessellation, closest_point.cpp

/** Weights of the (at most kMaxPatchPoints) points of one patch at one parameter value. */
constexpr int kMaxPatchPoints = 20;
struct PatchWeights {
  OpenSubdiv::Far::ConstIndexArray points;  // indices into LimitSurface::Impl::points
  std::array<double, kMaxPatchPoints> w, wu, wv, wuu, wuv, wvv;
};

struct LimitSurface::Impl {
  ControlMesh mesh;
  FaceAdjacency adjacency;
  std::vector<std::vector<int>> vertexFaces;  // faces around each control vertex
  double scale = 1.0;

  std::unique_ptr<const OpenSubdiv::Far::PatchTable> patchTable;
  std::unique_ptr<const OpenSubdiv::Far::PatchMap> patchMap;
  // Patch points: the control vertices, then refined vertices and end-cap points, whose
  // positions come from stencils over the control vertices (CSR rows, one per point beyond
  // the control vertices, each renormalised to sum to 1). Positions are stored relative to
  // `origin` (the bounding-box centre) so that a mesh far from the world origin loses no
  // precision in the derivatives, whose weights are large and of both signs.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;
  std::vector<int> stencilOffsets;  // size rows + 1
  std::vector<int> stencilIndices;
  std::vector<double> stencilWeights;

  mutable std::once_flag locatorOnce;
  mutable std::shared_ptr<const SurfaceLocator> locator;

  /** Basis weights of the patch holding an already checked point. */
  void patchWeights(const SurfacePoint& p, PatchWeights& out) const;
  void evaluateChecked(const SurfacePoint& p, SurfaceEval& out) const;
  const SurfaceLocator& surfaceLocator(const LimitSurface& owner) const;
};

/** The 3 x 2 Jacobian [x_u x_v] of an evaluation. */
inline Eigen::Matrix<double, 3, 2> jacobian(const SurfaceEval& e) {
  Eigen::Matrix<double, 3, 2> j;
  j << e.xu, e.xv;
  return j;
}

}  // namespace cw::core
