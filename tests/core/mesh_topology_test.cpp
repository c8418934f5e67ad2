#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_topology.h"
#include "core/mesh/sample_meshes.h"
#include "tests/test_paths.h"

#include <gtest/gtest.h>

using namespace cw::core;

TEST(MeshTopology, BunnyIsAClosedGenusZeroSurface) {
  const MeshTopology t = analyzeTopology(importMesh(cw::test::sampleFile("bunny.obj")).mesh);
  EXPECT_EQ(t.vertexCount, 1839);
  EXPECT_EQ(t.faceCount, 3674);
  EXPECT_EQ(t.edgeCount, 3 * 3674 / 2);
  EXPECT_TRUE(t.closed);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.eulerCharacteristic, 2);
  ASSERT_TRUE(t.genus.has_value());
  EXPECT_EQ(*t.genus, 0);
  EXPECT_EQ(t.valenceHistogram.begin()->first, 3);
  EXPECT_EQ(t.valenceHistogram.rbegin()->first, 10);
  int total = 0;
  for (const auto& [valence, count] : t.valenceHistogram) total += count;
  EXPECT_EQ(total, 1839);
}

TEST(MeshTopology, TorusHasGenusOne) {
  const MeshTopology t = analyzeTopology(makeTorus(1.0, 0.35, 24, 12));
  EXPECT_TRUE(t.closed);
  EXPECT_EQ(t.eulerCharacteristic, 0);
  EXPECT_EQ(*t.genus, 1);
  EXPECT_EQ(t.valenceHistogram.size(), 1u);  // regular: every vertex has valence 6
  EXPECT_EQ(t.valenceHistogram.begin()->first, 6);
}

TEST(MeshTopology, DiskPatchHasOneBoundaryLoop) {
  const MeshTopology t = analyzeTopology(makeDiskPatch(4, 0.2));
  EXPECT_FALSE(t.closed);
  EXPECT_EQ(t.boundaryLoops, 1);
  EXPECT_EQ(t.boundaryEdgeCount, 6 * 4);
  EXPECT_EQ(t.eulerCharacteristic, 1);
  EXPECT_FALSE(t.genus.has_value());
}

TEST(MeshTopology, TwoComponentsAreCounted) {
  ControlMesh a = makeIcosphere(0), b = makeIcosphere(0);
  ControlMesh both;
  both.vertices.resize(a.vertexCount() * 2, 3);
  both.vertices << a.vertices, (b.vertices.array() + 5.0).matrix();
  both.faces.resize(a.faceCount() * 2, 3);
  both.faces << a.faces, (b.faces.array() + a.vertexCount()).matrix();
  const MeshTopology t = analyzeTopology(both);
  EXPECT_EQ(t.components, 2);
  EXPECT_EQ(t.eulerCharacteristic, 4);
  EXPECT_EQ(*t.genus, 0);
}

TEST(MeshTopology, FaceAdjacencyIsSymmetric) {
  const ControlMesh m = makeIcosphere(2);
  const FaceAdjacency adj = computeFaceAdjacency(m);
  for (int f = 0; f < m.faceCount(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int g = adj.neighbourFace[f][i], j = adj.neighbourEdge[f][i];
      ASSERT_GE(g, 0);
      EXPECT_EQ(adj.neighbourFace[g][j], f);
      EXPECT_EQ(adj.neighbourEdge[g][j], i);
      // The shared edge runs the other way in the neighbour.
      EXPECT_EQ(m.faces(g, j), m.faces(f, (i + 1) % 3));
      EXPECT_EQ(m.faces(g, (j + 1) % 3), m.faces(f, i));
    }
}
