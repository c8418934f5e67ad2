#pragma once
// Closed loops of curve pieces in a sketch (seed paper 001_*, section 3.4): the skeleton's
// faces, to be filled with surface patches. The sketch is read as a graph: its nodes are the
// connection points (several curves meeting at one place are one node) and the ends of open
// curves, its edges the curve pieces between consecutive nodes along each curve.
#include "core/sketch/sketch.h"

#include <optional>
#include <string>
#include <vector>

namespace cw::core {

struct SketchGraph {
  struct Edge {
    int from = 0, to = 0;  ///< nodes
    PieceRef piece;        ///< from node `from` to node `to`
    double length = 0;
  };
  std::vector<Eigen::Vector3d> nodes;
  std::vector<Edge> edges;
};

SketchGraph sketchGraph(const Sketch& sketch);

/** The loops that bound the sketch's faces: a shortest basis of its cycles (by length), each
 *  cycle simple and of at most `maxSides` pieces. */
std::vector<SketchLoop> findLoops(const Sketch& sketch, int maxSides = 8);

/** The loop around a picked point: of the faces' loops, the smallest one (by area seen along
 *  `viewDirection`) whose outline, seen that way, holds the point. Nothing when none does;
 *  `why` then says so. */
std::optional<SketchLoop> loopAt(const Sketch& sketch, const Eigen::Vector3d& point,
                                 const Eigen::Vector3d& viewDirection, std::string* why = nullptr);

/** The loop's outline: `perPiece` points on each piece, in order (the next piece's first point
 *  not repeated). */
std::vector<Eigen::Vector3d> loopOutline(const Sketch& sketch, const SketchLoop& loop, int perPiece);

}  // namespace cw::core
