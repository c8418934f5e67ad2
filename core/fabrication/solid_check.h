#pragma once
#include "core/fabrication/solid_mesh.h"

#include <string>
#include <vector>

namespace cw::core {

/** What CGAL's Polygon Mesh Processing says of a solid before it is written. */
struct SolidCheck {
  bool manifold = false;         ///< every edge on two faces, every vertex a single fan, consistent winding
  bool closed = false;           ///< no border edges
  bool outwardOriented = false;  ///< normals point out of the enclosed volume
  bool selfIntersecting = true;
  double volume = 0.0;           ///< of the whole solid
  double area = 0.0;
  int components = 0;
  std::vector<int> vertexComponent;     ///< per vertex, the component it belongs to
  std::vector<double> componentVolume;  ///< per component

  /** The first failed requirement in words, or empty when the solid is printable. */
  std::string problem() const;
};

/** Runs the checks. The later checks (closed, orientation, self-intersection, volume) need a
 *  manifold mesh and are left false when it is not. `threads` 0: all cores. */
SolidCheck checkSolid(const SolidMesh& mesh, int threads = 0);

}  // namespace cw::core
