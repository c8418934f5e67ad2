// Curve families (seed paper 002_*, section 4.1): slices of a sphere by parallel planes are
// circles of the analytic radii, rotating planes give great circles, a silhouette is the
// sphere's rim, every sample lies on its edge and face, faces in the plane give only their
// edges, a region cuts the slices, and a family that misses is refused by name.
#include "core/analogy/mesh_slices.h"
#include "core/analogy/region_file.h"
#include "core/mesh/sample_meshes.h"
#include "tests/core/sketch_test_support.h"

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <cmath>

using namespace cw::core;
using ::testing::HasSubstr;
using cw::test::errorOf;

namespace {

/** An icosphere of 2562 vertices: edges about 0.08 long, so its flat faces lie within
 *  0.08^2 / 8 of the unit sphere, and a slice's points within that of the analytic circle. */
const ControlMesh& sphere() {
  static const ControlMesh mesh = makeIcosphere(4);
  return mesh;
}
constexpr double kChordSag = 1.5e-3;

/** The box [-1, 1]^3, two triangles per side, counter-clockwise from outside. */
ControlMesh box() {
  ControlMesh m;
  m.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.vertices.row(i) << (i & 1 ? 1 : -1), (i & 2 ? 1 : -1), (i & 4 ? 1 : -1);
  m.faces.resize(12, 3);
  m.faces << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return m;
}

void expectSamplesOnTheirFaces(const ControlMesh& mesh, const Slice& s) {
  for (const SliceSample& x : s.samples) {
    Eigen::Vector3d fromFace = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) fromFace += x.barycentric[k] * mesh.vertices.row(mesh.faces(x.face, k)).transpose();
    EXPECT_LT((fromFace - x.position).norm(), 1e-12);
    const Eigen::Vector3d onEdge = (1 - x.t) * mesh.vertices.row(x.a).transpose() + x.t * mesh.vertices.row(x.b).transpose();
    EXPECT_LT((onEdge - x.position).norm(), 1e-12);
    EXPECT_NEAR(x.barycentric.sum(), 1.0, 1e-12);
  }
}

}  // namespace

TEST(MeshSlices, parallelPlanesCutASphereInCirclesOfTheAnalyticRadii) {
  SliceFamily f;
  f.direction = Eigen::Vector3d(0, 0, 1);
  f.count = 5;  // at z = -0.8, -0.4, 0, 0.4, 0.8
  const std::vector<Slice> slices = sliceMesh(sphere(), {f});
  ASSERT_EQ(slices.size(), 5u);
  for (const Slice& s : slices) {
    EXPECT_TRUE(s.closed);
    const double z = s.samples.front().position.z(), radius = std::sqrt(1 - z * z);
    EXPECT_NEAR(std::abs(z), std::round(std::abs(z) / 0.4) * 0.4, 1e-9);
    double worst = 0;
    for (const SliceSample& x : s.samples) {
      EXPECT_NEAR(x.position.z(), z, 1e-12);  // in the plane
      worst = std::max(worst, std::abs(std::hypot(x.position.x(), x.position.y()) - radius));
    }
    EXPECT_LT(worst, kChordSag) << "z = " << z;
    EXPECT_GT(s.samples.size(), 30u);
    expectSamplesOnTheirFaces(sphere(), s);
    EXPECT_NEAR(s.e1.cross(s.e2).dot(s.normal), 1.0, 1e-12);
  }
}

TEST(MeshSlices, planesRotatingAboutAnAxisCutASphereInGreatCircles) {
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 1, 0)}) {
    SliceFamily f;
    f.kind = SliceFamilyKind::Rotating;
    f.direction = axis;
    f.count = 6;
    f.centre = Eigen::Vector3d::Zero();
    const std::vector<Slice> slices = sliceMesh(sphere(), {f});
    ASSERT_EQ(slices.size(), 6u);
    for (const Slice& s : slices) {
      EXPECT_TRUE(s.closed);
      EXPECT_NEAR(s.normal.dot(axis.normalized()), 0.0, 1e-12);  // the plane holds the axis
      for (const SliceSample& x : s.samples) {
        EXPECT_NEAR(x.position.dot(s.normal), 0.0, 1e-12);
        EXPECT_NEAR(x.position.norm(), 1.0, kChordSag);
      }
      expectSamplesOnTheirFaces(sphere(), s);
    }
  }
}

TEST(MeshSlices, theSilhouetteOfASphereIsItsRim) {
  SliceFamily f;
  f.kind = SliceFamilyKind::Silhouette;
  f.direction = Eigen::Vector3d(0, 0, -1);
  const std::vector<Slice> slices = sliceMesh(sphere(), {f});
  ASSERT_EQ(slices.size(), 1u);
  EXPECT_TRUE(slices[0].closed);
  for (const SliceSample& x : slices[0].samples) {
    EXPECT_LT(std::abs(x.position.z()), 0.1);  // within an edge of the equator
    EXPECT_NEAR(x.position.norm(), 1.0, kChordSag);
  }
}

TEST(MeshSlices, aFaceInThePlaneGivesOnlyItsEdges) {
  // The plane z = 1 holds the box's top: its four corners are on it, its diagonal is not a contour.
  std::vector<double> field;
  const ControlMesh b = box();
  for (int v = 0; v < 8; ++v) field.push_back(b.vertices(v, 2) - 1);
  const std::vector<Slice> slices = contoursOf(b, field);
  ASSERT_EQ(slices.size(), 1u);
  EXPECT_TRUE(slices[0].closed);
  ASSERT_EQ(slices[0].samples.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(slices[0].samples[k].position.z(), 1.0);
    const Eigen::Vector3d step = slices[0].samples[(k + 1) % 4].position - slices[0].samples[k].position;
    EXPECT_DOUBLE_EQ(step.norm(), 2.0);  // along the square's sides, never across
  }
  expectSamplesOnTheirFaces(b, slices[0]);
}

TEST(MeshSlices, aRegionCutsTheSlicesToIt) {
  std::vector<char> upper;
  for (int v = 0; v < sphere().vertexCount(); ++v) upper.push_back(sphere().vertices(v, 2) > 0.3);
  SliceFamily f;
  f.direction = Eigen::Vector3d(1, 0, 0);
  f.count = 7;
  const std::vector<Slice> slices = sliceMesh(sphere(), {f}, upper);
  ASSERT_FALSE(slices.empty());
  for (const Slice& s : slices) {
    EXPECT_FALSE(s.closed);
    for (const SliceSample& x : s.samples)
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(upper[static_cast<std::size_t>(sphere().faces(x.face, k))]);
  }
}

TEST(MeshSlices, aFamilyThatMissesIsRefusedByName) {
  SliceFamily away;
  away.kind = SliceFamilyKind::Rotating;
  away.count = 3;
  away.centre = Eigen::Vector3d(5, 5, 0);  // the planes about this axis pass beside the sphere
  SliceFamily fine;
  EXPECT_THAT(errorOf([&] { sliceMesh(sphere(), {fine, away}); }), HasSubstr("slice family 2 (rotating along 0,0,1) misses the mesh"));
  std::vector<char> pole(static_cast<std::size_t>(sphere().vertexCount()), 0);
  pole[0] = 1;  // one vertex: no whole face
  EXPECT_THAT(errorOf([&] { sliceMesh(sphere(), {fine}, pole); }), HasSubstr("misses the region"));
  EXPECT_THAT(errorOf([&] { sliceMesh(sphere(), {fine}, {1, 0}); }), HasSubstr("2 vertex flags for a mesh of 2562"));
  SliceFamily none = fine;
  none.count = 0;
  EXPECT_THAT(errorOf([&] { sliceMesh(sphere(), {none}); }), HasSubstr("at least one plane"));
  none.count = 2;
  none.direction = Eigen::Vector3d::Zero();
  EXPECT_THAT(errorOf([&] { sliceMesh(sphere(), {none}); }), HasSubstr("non-zero"));
}

TEST(MeshSlices, familiesAreReadFromText) {
  const SliceFamily p = parseSliceFamily("parallel:z:30");
  EXPECT_EQ(p.kind, SliceFamilyKind::Parallel);
  EXPECT_EQ(p.count, 30);
  EXPECT_EQ(p.direction, Eigen::Vector3d(0, 0, 1));
  const SliceFamily r = parseSliceFamily("rotating:0,3,4:12");
  EXPECT_EQ(r.kind, SliceFamilyKind::Rotating);
  EXPECT_NEAR((r.direction - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 0, 1e-15);
  EXPECT_EQ(parseSliceFamily("silhouette:x").kind, SliceFamilyKind::Silhouette);
  const SliceFamily every = parseSliceFamily("parallel:x:every=0.25");
  EXPECT_EQ(every.spacing, 0.25);
  const std::vector<SlicePlane> planes = slicePlanes(sphere(), every);  // x from -1 to 1: at -0.875, -0.625, ...
  ASSERT_EQ(planes.size(), 8u);
  for (std::size_t k = 0; k < planes.size(); ++k) EXPECT_NEAR(planes[k].offset, -0.875 + 0.25 * k, 1e-12);
  EXPECT_THAT(errorOf([] { parseSliceFamily("parallel:x:every=-1"); }), HasSubstr("spacing \"-1\" must be a positive"));
  SliceFamily dense = every;
  dense.spacing = 1e-6;
  EXPECT_THAT(errorOf([&] { slicePlanes(sphere(), dense); }), HasSubstr("more than 10000 planes"));
  dense.spacing = 5;
  EXPECT_THAT(errorOf([&] { slicePlanes(sphere(), dense); }), HasSubstr("larger than the mesh (2.000000 across)"));
  SliceFamily many;
  many.count = 2000000000;
  EXPECT_THAT(errorOf([&] { slicePlanes(sphere(), many); }), HasSubstr("at most 10000 planes, not 2000000000"));
  EXPECT_THAT(errorOf([] { parseSliceFamily("spiral:z:3"); }), HasSubstr("not a slice family"));
  EXPECT_THAT(errorOf([] { parseSliceFamily("parallel:w:3"); }), HasSubstr("direction \"w\""));
  EXPECT_THAT(errorOf([] { parseSliceFamily("parallel:z:0"); }), HasSubstr("plane count \"0\""));
  EXPECT_THAT(errorOf([] { parseSliceFamily("parallel:z:2.5"); }), HasSubstr("whole number"));
  EXPECT_THAT(errorOf([] { parseSliceFamily("rotating:0,0,0:3"); }), HasSubstr("non-zero"));
}

TEST(MeshSlices, regionFilesRoundTripAndBadOnesAreRefusedByName) {
  const std::vector<char> region{1, 0, 0, 1, 1, 0};
  EXPECT_EQ(regionFromJson(regionToJson(region), 6), region);
  EXPECT_THAT(errorOf([] { regionFromJson("{\"vertices\": [1, 6]}", 6); }), HasSubstr("region entry 1 (6) is not a vertex index below 6"));
  EXPECT_THAT(errorOf([] { regionFromJson("{\"vertices\": [1.5]}", 6); }), HasSubstr("region entry 0 (1.5)"));
  EXPECT_THAT(errorOf([] { regionFromJson("{\"vertex\": []}", 6); }), HasSubstr("needs a \"vertices\" list"));
  EXPECT_THAT(errorOf([] { regionFromJson("{\"vertices\": [", 6); }), HasSubstr("not JSON"));
}
