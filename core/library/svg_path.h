#pragma once
#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cw::core {

/** A problem in SVG path data, at a 1-based character position of the string. */
class PathDataError : public std::runtime_error {
public:
  PathDataError(int position, const std::string& what) : std::runtime_error(what), position_(position) {}
  int position() const { return position_; }

private:
  int position_;
};

/** One subpath as the points a Catmull-Rom library curve passes through. */
struct PathPoints {
  std::vector<Eigen::Vector2d> points;
  bool closed = false;
};

/** Parses SVG path data (the `d` attribute; SVG 1.1 / 2 grammar with M L H V C S Q T A Z, each
 *  absolute or relative, implicit repeats, compact numbers and flags) into points on the path:
 *  every segment's end point; for C, S, Q and T also the points at Bezier parameter 1/3 and 2/3;
 *  an arc A is cut into ceil(sweep / 45 degrees) (at least 2) equal angular steps and gives each
 *  step's end point. Coordinates stay in the path's user space (y down). Consecutive
 *  duplicates are dropped, as is the repeated start of a subpath closed by Z; subpaths with
 *  fewer than two distinct points are skipped.
 *
 *  Written here because no Debian library turns path data into control points: XML parsers
 *  stop at the attribute string, and renderers (librsvg, cairo) flatten to pixels.
 *  At the first malformed character: throws PathDataError, or, with `stoppedAt`, keeps the
 *  subpaths and segments before the failing command (as SVG renderers do, SVG 1.1 F.2) and
 *  stores the error there. */
std::vector<PathPoints> parsePathData(const std::string& d, std::optional<PathDataError>* stoppedAt = nullptr);

/** Parses a `transform` attribute (matrix, translate, scale, rotate with optional centre,
 *  skewX, skewY; a list composes left to right) into a 3 x 3 affine matrix. Throws
 *  PathDataError. */
Eigen::Matrix3d parseTransform(const std::string& text);

/** Parses the `points` attribute of a polyline or polygon. Throws PathDataError. */
std::vector<Eigen::Vector2d> parsePointList(const std::string& text);

}  // namespace cw::core
