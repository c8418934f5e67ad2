// Meshes written by other projects' tools (tests/data/realworld/SOURCES.md): each is either read
// as it is, or refused naming its defect and then repaired into a valid surface that keeps every
// triangle the repair did not report removing.
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_export.h"
#include "core/util/input_error.h"
#include "tests/test_paths.h"

#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <regex>
#include <sstream>

using namespace cw::core;
using ::testing::HasSubstr;

namespace {

std::string realWorld(const std::string& name) { return cw::test::dataFile("realworld/" + name); }

std::string text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/** Triangles the file describes, counted without our readers: an OBJ face of n corners is n - 2
 *  triangles (after joining backslash-continued lines), an STL facet one, a PLY face its header's
 *  count (these files' faces are triangles). */
long trianglesInFile(const std::string& path) {
  const std::string ext = path.substr(path.rfind('.') + 1);
  std::string t = text(path);
  if (ext == "stl") {
    long facets = 0;
    for (std::size_t at = t.find("facet normal"); at != std::string::npos; at = t.find("facet normal", at + 1)) ++facets;
    return facets;
  }
  if (ext == "ply") {
    std::smatch m;
    return std::regex_search(t, m, std::regex("element face ([0-9]+)")) ? std::stol(m[1]) : -1;
  }
  t = std::regex_replace(t, std::regex("\\\\\r?\n"), " ");
  std::istringstream in(t);
  long triangles = 0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream tokens(line);
    std::string tag, corner;
    if (!(tokens >> tag) || tag != "f") continue;
    long n = 0;
    while (tokens >> corner) ++n;
    triangles += n - 2;
  }
  return triangles;
}

struct RealWorldCase {
  const char* file;
  const char* defect;  ///< what the strict import must name; empty: read as it is
};

class RealWorldMesh : public ::testing::TestWithParam<RealWorldCase> {};

}  // namespace

TEST_P(RealWorldMesh, IsReadOrRefusedByNameAndThenRepaired) {
  const RealWorldCase c = GetParam();
  const std::string path = realWorld(c.file);
  if (std::string(c.defect).empty()) {
    const MeshImportResult r = importMesh(path);
    EXPECT_GT(r.mesh.faceCount(), 0);
    MeshImportOptions repair;
    repair.repair = true;
    EXPECT_FALSE(importMesh(path, repair).repair.changed()) << "a valid file needs no repair";
    return;
  }
  try {
    importMesh(path);
    ADD_FAILURE() << c.file << " was read without a repair";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(c.defect));
  }
  MeshImportOptions repair;
  repair.repair = true;
  const MeshImportResult r = importMesh(path, repair);  // validated, or it would throw
  EXPECT_TRUE(r.repair.changed());
  // Written out and read back strictly: the repaired surface passes validation on its own.
  const MeshImportResult again = importMeshBytes(meshToObj(r.mesh), "obj", std::string("repaired ") + c.file);
  EXPECT_TRUE(again.mesh == r.mesh);
  const long removed = r.repair.degenerateFaces + r.repair.duplicateFaces;
  EXPECT_EQ(r.mesh.faceCount() + removed, trianglesInFile(path)) << r.repair.summary();
}

INSTANTIATE_TEST_SUITE_P(
    FromOtherProjects, RealWorldMesh,
    ::testing::Values(RealWorldCase{"comments.off", ""}, RealWorldCase{"cat_head.obj", ""},
                      RealWorldCase{"fan3.obj", "non-manifold edge"},
                      RealWorldCase{"hourglass_ico.obj", "non-manifold vertex"},
                      RealWorldCase{"joined_tetrahedra.obj", "non-manifold edge"},
                      RealWorldCase{"moebius.obj", "inconsistent orientation"},
                      RealWorldCase{"wallhole.obj", "zero area"},
                      RealWorldCase{"dolphins.ply", "non-manifold edge"},
                      RealWorldCase{"sphereWithHole.stl", "non-manifold vertex"}),
    [](const auto& info) {
      std::string n = info.param.file;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });
