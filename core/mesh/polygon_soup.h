#pragma once
#include <Eigen/Core>
#include <vector>

namespace cw::core {

/** Raw mesh data as a reader delivers it, before any validation: polygons of any size,
 *  indices not yet checked. */
struct PolygonSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<int>> polygons;
};

}  // namespace cw::core
