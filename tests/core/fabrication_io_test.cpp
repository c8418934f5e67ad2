// Solid files read back by independent readers: OpenMesh for STL, OBJ and PLY, lib3mf for 3MF.
#include "core/fabrication/capsule_union.h"
#include "core/fabrication/solid_check.h"
#include "core/fabrication/solid_io.h"
#include "core/util/input_error.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace cw::core {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

SolidMesh ringSolid() {
  std::vector<Vector3d> p;
  for (int i = 0; i < 32; ++i) p.push_back(12.0 * Vector3d(std::cos(i * M_PI / 16), std::sin(i * M_PI / 16), 0));
  std::vector<Capsule> caps;
  appendCurveCapsules({resampleCatmullRom(p, true, 0.02), true, 0.8}, 0, caps);
  VoxelMeshOptions o;
  o.voxelSize = 0.16;
  return *meshCapsuleUnion(caps, o);
}

double volumeOf(const OmMesh& m) {
  double six = 0;
  for (auto f : m.faces()) {
    std::vector<Vector3d> c;
    for (auto v : m.fv_range(f)) c.emplace_back(m.point(v)[0], m.point(v)[1], m.point(v)[2]);
    six += c[0].dot(c[1].cross(c[2]));
  }
  return six / 6;
}

class SolidFiles : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cw_solid_io_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SolidFiles, EachFormatReadsBackWithTheSameTrianglesAndVolume) {
  const SolidMesh solid = ringSolid();
  const double volume = signedVolume(solid);
  ASSERT_GT(volume, 0);
  for (const char* ext : {".stl", ".obj", ".ply"}) {
    const fs::path path = dir_ / (std::string("ring") + ext);
    writeSolid(solid, path.string());
    OmMesh m;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(m, path.string())) << ext;
    EXPECT_EQ(m.n_faces(), solid.triangleCount()) << ext;
    EXPECT_NEAR(volumeOf(m), volume, 1e-5 * volume) << ext;  // float coordinates in the files
    EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  }
  const fs::path path = dir_ / "ring.3mf";
  writeSolid(solid, path.string());
  const SolidMesh back = read3mf(path.string());
  EXPECT_EQ(back.triangleCount(), solid.triangleCount());
  EXPECT_EQ(back.vertices.size(), solid.vertices.size());
  EXPECT_NEAR(signedVolume(back), volume, 1e-5 * volume);
  EXPECT_EQ(checkSolid(back).problem(), "");
}

TEST_F(SolidFiles, The3mfPackageSaysMillimetres) {
  const fs::path path = dir_ / "unit.3mf";
  writeSolid(ringSolid(), path.string());
  bool millimetres = false;
  read3mf(path.string(), &millimetres);
  EXPECT_TRUE(millimetres);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(bytes.substr(0, 2), "PK");  // a zip package
}

TEST_F(SolidFiles, ExtensionsChooseTheFormat) {
  EXPECT_EQ(solidFormatFor("a.STL"), SolidFormat::Stl);
  EXPECT_EQ(solidFormatFor("dir.x/a.Obj"), SolidFormat::Obj);
  EXPECT_EQ(solidFormatFor("a.ply"), SolidFormat::Ply);
  EXPECT_EQ(solidFormatFor("a.3mf"), SolidFormat::ThreeMf);
  EXPECT_FALSE(solidFormatFor("a.step").has_value());
  EXPECT_FALSE(solidFormatFor("stl").has_value());
}

TEST_F(SolidFiles, BadPathsAreRefusedAndLeaveNothingBehind) {
  const SolidMesh solid = ringSolid();
  EXPECT_THROW(writeSolid(solid, (dir_ / "ring.step").string()), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "ring.step"));
  EXPECT_THROW(writeSolid(solid, (dir_ / "missing" / "ring.stl").string()), InputError);
  // A directory in the way of the rename: the directory is left as it was.
  fs::create_directories(dir_ / "taken.stl");
  EXPECT_THROW(writeSolid(solid, (dir_ / "taken.stl").string()), InputError);
  EXPECT_TRUE(fs::is_directory(dir_ / "taken.stl"));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 0u);  // no temporary file left
  EXPECT_THROW(read3mf((dir_ / "none.3mf").string()), InputError);
}

}  // namespace
}  // namespace cw::core
