#include "core/mesh/mesh_export.h"

#include "core/util/atomic_file.h"

#include <iomanip>
#include <sstream>

namespace cw::core {

// Written by hand rather than through OpenMesh's writer: that one goes through float and
// loses the precision a project-to-mesh round trip needs.
std::string meshToObj(const ControlMesh& mesh, const std::string& comment) {
  std::ostringstream out;
  out << std::setprecision(17);
  if (!comment.empty()) out << "# " << comment << "\n";
  for (int i = 0; i < mesh.vertexCount(); ++i)
    out << "v " << mesh.vertices(i, 0) << ' ' << mesh.vertices(i, 1) << ' ' << mesh.vertices(i, 2) << '\n';
  for (int i = 0; i < mesh.faceCount(); ++i)
    out << "f " << mesh.faces(i, 0) + 1 << ' ' << mesh.faces(i, 1) + 1 << ' ' << mesh.faces(i, 2) + 1 << '\n';
  return out.str();
}

void writeObj(const ControlMesh& mesh, const std::string& path, const std::string& comment) {
  writeFileAtomically(path, meshToObj(mesh, comment));
}

}  // namespace cw::core
