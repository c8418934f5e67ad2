#pragma once
#include <Eigen/Core>
#include <vector>

namespace cw::views {

/** A scored path, e.g. a virtual edge of the structural analysis coloured by its weakness
 *  score: a polyline of at least two points (so it can follow a curved surface rather than cut
 *  through it). Model units. */
struct ScoredSegment {
  std::vector<Eigen::Vector3d> points;
  double score = 0.0;
};

}  // namespace cw::views
