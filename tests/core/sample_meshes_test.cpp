#include "core/mesh/mesh_export.h"
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_topology.h"
#include "core/mesh/mesh_validation.h"
#include "core/mesh/sample_meshes.h"
#include "tests/test_paths.h"

#include <filesystem>
#include <gtest/gtest.h>

using namespace cw::core;

TEST(SampleMeshes, IcosphereHasTheExpectedCountsAndLiesOnTheSphere) {
  const ControlMesh m = makeIcosphere(2);
  EXPECT_EQ(m.vertexCount(), 162);
  EXPECT_EQ(m.faceCount(), 320);
  EXPECT_NO_THROW(validateControlMesh(m));
  for (int i = 0; i < m.vertexCount(); ++i) EXPECT_NEAR(m.vertices.row(i).norm(), 1.0, 1e-12);
  EXPECT_EQ(*analyzeTopology(m).genus, 0);
}

TEST(SampleMeshes, GeneratedSamplesAreValid) {
  EXPECT_NO_THROW(validateControlMesh(makeTorus(1.0, 0.35, 24, 12)));
  EXPECT_NO_THROW(validateControlMesh(makeDiskPatch(6, 0.25)));
}

// The shipped sample files are the generators' output: regenerate them with the same
// parameters if a generator changes.
TEST(SampleMeshes, ShippedFilesMatchTheGenerators) {
  struct Sample { const char* file; ControlMesh mesh; };
  const Sample samples[] = {{"icosphere.obj", makeIcosphere(2)},
                            {"torus.obj", makeTorus(1.0, 0.35, 24, 12)},
                            {"disk.obj", makeDiskPatch(6, 0.25)}};
  for (const auto& s : samples) {
    SCOPED_TRACE(s.file);
    const ControlMesh loaded = importMesh(cw::test::sampleFile(s.file)).mesh;
    ASSERT_EQ(loaded.vertexCount(), s.mesh.vertexCount());
    ASSERT_EQ(loaded.faces, s.mesh.faces);
    // OpenMesh's OBJ reader parses in single precision.
    EXPECT_LT((loaded.vertices - s.mesh.vertices).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(MeshExport, ObjRoundTripKeepsTopology) {
  const ControlMesh m = makeTorus(1.0, 0.35, 8, 6);
  const std::string path = (std::filesystem::temp_directory_path() / "curvework_torus_rt.obj").string();
  writeObj(m, path);
  const ControlMesh back = importMesh(path).mesh;
  EXPECT_EQ(back.faces, m.faces);
  std::filesystem::remove(path);
}
