#pragma once
// Curve families on a triangle mesh (seed paper 002_*, section 4.1): slices by parallel planes,
// by planes rotating about an axis, and silhouettes for a view direction. Each slice is an open
// or closed polyline whose samples know the mesh edge (and so every face) they lie on.
#include "core/mesh/control_mesh.h"

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

namespace cw::core {

enum class SliceFamilyKind {
  Parallel,    ///< planes with normal `direction`, evenly spaced across the mesh
  Rotating,    ///< planes containing the axis `direction` through `centre`, evenly turned over 180 degrees
  Silhouette,  ///< where the surface turns away from a viewer looking along `direction`
};

struct SliceFamily {
  SliceFamilyKind kind = SliceFamilyKind::Parallel;
  Eigen::Vector3d direction{0, 0, 1};
  int count = 10;  ///< planes (ignored for silhouettes)
  /** Parallel planes only: when positive, planes this far apart across the mesh instead of
   *  `count` of them (the first half a spacing in). */
  double spacing = 0;
  /** The rotating planes' axis passes through here; NaN (the default): the bounding box centre. */
  Eigen::Vector3d centre = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

/** Parses "parallel:DIR:COUNT", "parallel:DIR:every=SPACING", "rotating:AXIS:COUNT" or
 *  "silhouette:DIR", DIR one of x, y, z or three numbers "a,b,c". Throws InputError naming the
 *  part that is wrong. */
SliceFamily parseSliceFamily(const std::string& text);

/** Where a slice sample lies: on mesh edge (a, b) at (1 - t) x_a + t x_b (t = 0 on a vertex). */
struct SliceSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int a = 0, b = 0;
  double t = 0;
  int face = -1;  ///< the face of the segment leaving this sample (of the one entering it, at an open end)
  /** Barycentric coordinates in `face` (the weights of its three corners, in face order). */
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};

struct Slice {
  std::vector<SliceSample> samples;
  bool closed = false;
  int family = 0;  ///< index into the families sliced
  /** The plane the slice is drawn in for the analogy: its normal, and an orthonormal basis
   *  (e1, e2) of it with e1 x e2 = normal. For a silhouette, the plane facing the viewer. */
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), normal{0, 0, 1}, e1{1, 0, 0}, e2{0, 1, 0};
};

struct SlicePlane {
  Eigen::Vector3d normal{0, 0, 1};  ///< unit
  double offset = 0;                ///< the plane holds the points x with normal . x = offset
};

/** The planes of a family over `mesh`: parallel ones at (k + 1/2) / count of the way across the
 *  mesh's extent along the direction (or `spacing` apart), rotating ones turned by 180 / count
 *  degrees each. Throws InputError for a count below 1, a spacing giving more than
 *  kMaxSlicePlanes planes, a zero or non-finite direction, or a silhouette family. */
constexpr int kMaxSlicePlanes = 10000;
std::vector<SlicePlane> slicePlanes(const ControlMesh& mesh, const SliceFamily& family);

/** Area-weighted vertex normals (unit; zero where every adjacent face is degenerate). */
std::vector<Eigen::Vector3d> vertexNormals(const ControlMesh& mesh);

/** The zero set of a per-vertex field as polylines. A vertex where the field is exactly 0
 *  counts as positive, so every face holds no segment or one; a face lying in the zero set
 *  then contributes only its edges next to negative faces (section 4.1's degenerate case). With
 *  `faceInRegion` (empty: every face), only segments in faces of the region are kept, so a
 *  contour leaving the region is cut there. */
std::vector<Slice> contoursOf(const ControlMesh& mesh, const std::vector<double>& field,
                              const std::vector<char>& faceInRegion = {});

/** Every family's slices (or silhouettes) of `mesh`, in family order, each slice's frame set.
 *  `vertexInRegion` (empty: everywhere) keeps only the parts in faces whose corners are all in
 *  the region. Throws InputError for a bad family, a region of the wrong size, or a family
 *  that yields no slice at all ("misses the mesh", named by its number, the first 1). */
std::vector<Slice> sliceMesh(const ControlMesh& mesh, const std::vector<SliceFamily>& families,
                             const std::vector<char>& vertexInRegion = {});

/** The slice's sample positions, in order. */
std::vector<Eigen::Vector3d> slicePositions(const Slice& slice);

}  // namespace cw::core
