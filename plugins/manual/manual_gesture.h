#pragma once
// The Manual Layout mode's gesture state, shared by its files (not part of the mode's interface).
#include "plugins/manual/manual_mode.h"

#include <Eigen/Core>
#include <QPoint>
#include <vector>

namespace cw::plugins {

/** The state of one press-drag-release on the view. */
struct ManualMode::Gesture {
  Tool tool = Tool::Select;
  int curve = -1;                 ///< the curve pressed on
  double t = 0.0;                 ///< where on it
  Eigen::Vector3d pressPoint{0, 0, 0};
  QPoint pressScreen;
  Eigen::Vector3d dragPoint{0, 0, 0};
  Eigen::Vector3d viewDirection{0, 0, -1};
  // Rotate: the curve's vertices and frame at the press.
  std::vector<Eigen::Vector3d> startPositions;
  Eigen::Vector3d centre{0, 0, 0}, normal{0, 0, 1};
  double startScale = 1.0;
  bool moving = false;            ///< Select: the pointer has left the press point
};

}  // namespace cw::plugins
