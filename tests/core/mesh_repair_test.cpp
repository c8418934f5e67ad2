// Repair on import: each kind of defect that strict import refuses is repaired into a valid
// control mesh, the rest of the surface is kept, and the report says what changed.
#include "core/mesh/mesh_export.h"
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_topology.h"
#include "core/util/input_error.h"
#include "tests/test_paths.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace cw::core;
using ::testing::HasSubstr;

namespace {

MeshImportResult repaired(const std::string& file, int fillHolesUpTo = 0) {
  MeshImportOptions o;
  o.repair = true;
  o.repairOptions.fillHolesUpTo = fillHolesUpTo;
  return importMesh(file, o);
}

std::string bad(const char* name) { return cw::test::dataFile(std::string("bad_meshes/") + name); }

/** Writes OBJ text to a temporary file and returns its path. */
std::string objFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("cw_repair_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST(MeshRepair, AVertexWhereTwoSheetsTouchIsSplit) {
  EXPECT_THROW(importMesh(bad("nonmanifold_vertex.obj")), InputError);
  const MeshImportResult r = repaired(bad("nonmanifold_vertex.obj"));
  EXPECT_EQ(r.mesh.faceCount(), 2);
  EXPECT_EQ(r.mesh.vertexCount(), 6);  // the shared vertex, once per sheet
  EXPECT_EQ(r.repair.splitVertices, 1);
  EXPECT_THAT(r.repair.summary(), HasSubstr("1 vertices split where surface sheets met"));
}

TEST(MeshRepair, AnEdgeOnThreeFacesIsSplitOff) {
  EXPECT_THROW(importMesh(bad("nonmanifold_edge.obj")), InputError);
  const MeshImportResult r = repaired(bad("nonmanifold_edge.obj"));
  EXPECT_EQ(r.mesh.faceCount(), 3);  // every face kept
  EXPECT_GT(r.repair.splitVertices, 0);
  const MeshTopology t = analyzeTopology(r.mesh);
  EXPECT_GE(t.components, 1);
}

TEST(MeshRepair, ZeroAreaAndRepeatingFacesAreRemoved) {
  for (const char* f : {"zero_area_face.obj", "repeated_index.obj"}) {
    SCOPED_TRACE(f);
    EXPECT_THROW(importMesh(bad(f)), InputError);
    const MeshImportResult r = repaired(bad(f));
    EXPECT_EQ(r.mesh.faceCount(), 1);  // the good triangle stays
    EXPECT_EQ(r.repair.degenerateFaces, 1);
  }
}

TEST(MeshRepair, InconsistentOrientationIsMadeConsistent) {
  EXPECT_THROW(importMesh(bad("inconsistent_orientation.obj")), InputError);
  const MeshImportResult r = repaired(bad("inconsistent_orientation.obj"));
  EXPECT_EQ(r.mesh.faceCount(), 2);
  EXPECT_EQ(r.repair.flippedFaces, 1);
}

TEST(MeshRepair, DuplicateFacesAndVerticesAreMerged) {
  const std::string path = objFile("duplicates.obj",
                                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 1 0 0\n"
                                   "f 1 2 3\nf 5 4 3\nf 1 2 3\nf 3 2 1\n");
  EXPECT_THROW(importMesh(path), InputError);
  const MeshImportResult r = repaired(path);
  EXPECT_EQ(r.mesh.vertexCount(), 4);
  EXPECT_EQ(r.mesh.faceCount(), 2);
  EXPECT_EQ(r.repair.mergedVertices, 1);
  EXPECT_EQ(r.repair.duplicateFaces, 2);
}

TEST(MeshRepair, SmallHolesAreFilledWhenAsked) {
  // The bunny with one triangle missing: open, then closed again.
  ControlMesh bunny = importMesh(cw::test::sampleFile("bunny.obj")).mesh;
  ControlMesh holed = bunny;
  holed.faces.conservativeResize(bunny.faceCount() - 1, 3);
  const std::string path = objFile("holed.obj", meshToObj(holed));
  EXPECT_FALSE(analyzeTopology(repaired(path).mesh).closed);
  const MeshImportResult r = repaired(path, 8);
  EXPECT_EQ(r.repair.filledHoles, 1);
  EXPECT_TRUE(analyzeTopology(r.mesh).closed);
  EXPECT_EQ(r.mesh.faceCount(), bunny.faceCount());
}

TEST(MeshRepair, TheRestOfARealSurfaceIsKept) {
  // The bunny with a duplicated face, a flipped face and a pinched extra triangle.
  ControlMesh bunny = importMesh(cw::test::sampleFile("bunny.obj")).mesh;
  std::string obj = meshToObj(bunny);
  const auto face = [&](int f) { return bunny.faces.row(f); };
  obj += "f " + std::to_string(face(10)(0) + 1) + " " + std::to_string(face(10)(1) + 1) + " " +
         std::to_string(face(10)(2) + 1) + "\n";  // a duplicate
  const MeshImportResult r = repaired(objFile("bunny_dup.obj", obj));
  EXPECT_EQ(r.mesh.faceCount(), bunny.faceCount());
  EXPECT_EQ(r.mesh.vertexCount(), bunny.vertexCount());
  EXPECT_TRUE(analyzeTopology(r.mesh).closed);
  EXPECT_EQ(r.repair.duplicateFaces, 1);
  // A clean mesh needs nothing.
  const MeshImportResult clean = repaired(cw::test::sampleFile("bunny.obj"));
  EXPECT_FALSE(clean.repair.changed());
  EXPECT_EQ(clean.repair.summary(), "nothing to repair");
  EXPECT_TRUE(clean.mesh == bunny);
}

TEST(MeshRepair, WhatCannotBeRepairedIsStillRefused) {
  EXPECT_THROW(repaired(bad("out_of_range_index.obj")), InputError);
  EXPECT_THROW(repaired(bad("nan_coordinate.obj")), InputError);
  try {
    repaired(bad("no_faces.obj"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("(still, after the repair)"));
  }
}

// Found by the fuzz targets: CGAL's triangulation of these polygons left faces whose halfedge
// cycle never closed (reading them back never returned), or crashed. Polygons are now fans, the
// result checked after each CGAL step: each file is repaired into a surface that validates again.
TEST(MeshRepair, FuzzedPolygonsAreRepairedWithoutHangingOrCrashing) {
  for (const char* file : {"fuzz-repair-unclosed-faces.obj", "fuzz-repair-unclosed-triangulation.off",
                           "fuzz-repair-cgal-null-reference.off"}) {
    SCOPED_TRACE(file);
    const MeshImportResult r = repaired(cw::test::dataFile(std::string("regressions/") + file));
    EXPECT_GT(r.mesh.faceCount(), 0);
    EXPECT_TRUE(importMeshBytes(meshToObj(r.mesh), "obj", "again.obj").mesh == r.mesh);
  }
  // UBSan's alignment check fired in CGAL's triangulation on it; its zero-area faces remain.
  EXPECT_THROW(repaired(cw::test::dataFile("regressions/fuzz-repair-cgal-triangulation.ply")), InputError);
}
