#include "core/mesh/loop_refine.h"

#include "core/mesh/openmesh_traits.h"

#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

namespace cw::core {
using openmesh::TriMesh;

ControlMesh loopRefine(const ControlMesh& mesh, int levels) {
  if (levels <= 0) return mesh;
  TriMesh tm;
  std::vector<TriMesh::VertexHandle> vh(mesh.vertexCount());
  for (int i = 0; i < mesh.vertexCount(); ++i)
    vh[i] = tm.add_vertex(TriMesh::Point(mesh.vertices(i, 0), mesh.vertices(i, 1), mesh.vertices(i, 2)));
  for (int f = 0; f < mesh.faceCount(); ++f)
    tm.add_face(vh[mesh.faces(f, 0)], vh[mesh.faces(f, 1)], vh[mesh.faces(f, 2)]);
  OpenMesh::Subdivider::Uniform::LoopT<TriMesh, double> loop;
  loop.attach(tm);
  loop(static_cast<size_t>(levels));
  loop.detach();
  ControlMesh out;
  out.vertices.resize(static_cast<Eigen::Index>(tm.n_vertices()), 3);
  for (auto v : tm.vertices()) {
    const auto& p = tm.point(v);
    out.vertices.row(v.idx()) << p[0], p[1], p[2];
  }
  out.faces.resize(static_cast<Eigen::Index>(tm.n_faces()), 3);
  for (auto f : tm.faces()) {
    int c = 0;
    for (auto v : tm.fv_range(f)) out.faces(f.idx(), c++) = v.idx();
  }
  return out;
}

}  // namespace cw::core
