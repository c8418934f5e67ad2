#include "core/mesh/mesh_import.h"
#include "core/util/input_error.h"
#include "tests/test_paths.h"

#include <filesystem>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

using cw::core::importMesh;
using cw::core::InputError;
using cw::test::dataFile;
using ::testing::HasSubstr;

namespace {

std::string importError(const std::string& path) {
  try {
    importMesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(MeshImport, BunnyLoadsWithExpectedCounts) {
  const auto r = importMesh(cw::test::sampleFile("bunny.obj"));
  EXPECT_EQ(r.mesh.vertexCount(), 1839);
  EXPECT_EQ(r.mesh.faceCount(), 3674);
  EXPECT_EQ(r.format, "obj");
  EXPECT_TRUE(r.notes.messages.empty());
}

TEST(MeshImport, ObjNegativeIndicesResolveRelativeToReadVertices) {
  const auto r = importMesh(dataFile("good_meshes/negative_indices.obj"));
  ASSERT_EQ(r.mesh.faceCount(), 2);
  // "f -3 -1 -2" after four vertices is vertices 2, 4, 3 (1-based) = 1, 3, 2.
  EXPECT_EQ(r.mesh.faces(1, 0), 1);
  EXPECT_EQ(r.mesh.faces(1, 1), 3);
  EXPECT_EQ(r.mesh.faces(1, 2), 2);
}

TEST(MeshImport, ObjTextureAndNormalReferencesAreAccepted) {
  const auto r = importMesh(dataFile("good_meshes/texture_normal_refs.obj"));
  EXPECT_EQ(r.mesh.vertexCount(), 4);
  EXPECT_EQ(r.mesh.faceCount(), 2);
}

TEST(MeshImport, PolygonsAreTriangulatedAndReported) {
  const auto r = importMesh(dataFile("good_meshes/quads.obj"));
  EXPECT_EQ(r.mesh.faceCount(), 4);
  EXPECT_EQ(r.notes.polygonsTriangulated, 2);
  ASSERT_FALSE(r.notes.messages.empty());
  EXPECT_THAT(r.notes.messages.front(), HasSubstr("triangulated 2"));
}

TEST(MeshImport, StlTriangleSoupsAreWeldedIntoAClosedCube) {
  for (const char* f : {"good_meshes/cube_ascii.stl", "good_meshes/cube_binary.stl"}) {
    SCOPED_TRACE(f);
    const auto r = importMesh(dataFile(f));
    EXPECT_EQ(r.mesh.vertexCount(), 8);  // 36 corners welded to 8
    EXPECT_EQ(r.mesh.faceCount(), 12);
  }
}

TEST(MeshImport, PlyAsciiAndBinaryAndOffLoad) {
  for (const char* f : {"good_meshes/cube_ascii.ply", "good_meshes/cube_binary.ply"}) {
    SCOPED_TRACE(f);
    const auto r = importMesh(dataFile(f));
    EXPECT_EQ(r.mesh.vertexCount(), 8);
    EXPECT_EQ(r.mesh.faceCount(), 12);
    EXPECT_DOUBLE_EQ(r.mesh.vertices(6, 0), 1.0);
  }
  const auto off = importMesh(dataFile("good_meshes/tetrahedron.off"));
  EXPECT_EQ(off.mesh.faceCount(), 4);
}

struct BadCase {
  const char* file;
  const char* expected;  // a piece of the message that names the problem and element
};

class BadMesh : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadMesh, IsRejectedWithAMessageNamingTheProblem) {
  const std::string message = importError(dataFile(std::string("bad_meshes/") + GetParam().file));
  EXPECT_THAT(message, HasSubstr(GetParam().expected));
}

INSTANTIATE_TEST_SUITE_P(
    EveryCase, BadMesh,
    ::testing::Values(
        BadCase{"does_not_exist.obj", "no such file"},
        BadCase{"empty.obj", "the file is empty"},
        BadCase{"unknown_format.xyz", "unknown mesh format '.xyz'"},
        BadCase{"unreadable.ply", "not a readable .ply file"},
        BadCase{"huge_counts.off", "vertex count 2000000000 is more than"},
        BadCase{"huge_count_binary.stl", "declares 1000000000 triangles, more than the 134-byte file can hold"},
        BadCase{"huge_count_binary.ply", "declares 500000000 vertex elements, more than the 226-byte file"},
        BadCase{"truncated_face_list.ply", "the file ends inside its face elements"},
        BadCase{"../regressions/ply-out-of-step.ply", "line 827 (vertex 817) has 2 values"},
        // Found by the fuzz targets (tests/fuzz): a 5 GB allocation, and a reader that never returned.
        BadCase{"../regressions/fuzz-off-zero-bytes.off", "not an OFF file"},
        BadCase{"../regressions/fuzz-ply-no-elements.ply", "PLY format version 'exs'"},
        BadCase{"../regressions/fuzz-off-counts-after-header.off", "the header's vertex count '' is not a count"},
        BadCase{"../regressions/fuzz-off-signed-corner.off", "corner '3-3' is not a count"},
        BadCase{"../regressions/fuzz-off-prefix-out-of-order.off", "not an OFF file"},
        BadCase{"no_vertices.obj", "no vertices"},
        BadCase{"no_faces.obj", "no faces"},
        BadCase{"nan_coordinate.obj", "line 2: non-finite number 'nan'"},
        BadCase{"inf_coordinate.off", "line 4: non-finite number 'inf'"},
        BadCase{"nan_coordinate_binary.stl", "vertex 1 has a non-finite coordinate"},
        BadCase{"out_of_range_index.obj", "line 5: face refers to vertex 9, but the file has 3 vertices"},
        BadCase{"out_of_range_index.off", "face 1 refers to vertex 7"},
        BadCase{"repeated_index.obj", "line 6: face uses the same vertex more than once"},
        BadCase{"zero_area_face.obj", "face 1 has zero area"},
        BadCase{"nonmanifold_edge.obj", "non-manifold edge (0, 1) is shared by 3 faces"},
        BadCase{"nonmanifold_vertex.obj", "non-manifold vertex 0"},
        BadCase{"inconsistent_orientation.obj", "inconsistent orientation"}),
    [](const auto& info) {
      std::string n = info.param.file;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(MeshImport, FolderInsteadOfFileIsRejected) {
  const auto dir = std::filesystem::temp_directory_path() / "curvework_test_folder.obj";
  std::filesystem::create_directories(dir);
  EXPECT_THAT(importError(dir.string()), HasSubstr("is a folder"));
  std::filesystem::remove(dir);
}
