#pragma once
#include "core/library/library_curve.h"

#include <string>
#include <vector>

namespace cw::core {

/** Reads the shapes of an SVG document as library curves, one per path (a path with several
 *  subpaths gives one curve per subpath): <path>, and also <polygon>, <polyline>, <line>,
 *  <rect>, <circle> and <ellipse>, as Inkscape and Illustrator write them. The transform
 *  attributes of the shape and of every enclosing <g>, <a> or nested <svg> are applied;
 *  definitions (<defs>, <clipPath>, <mask>, <symbol>, <marker>, <pattern>) and elements hidden
 *  with display:none are skipped.
 *
 *  Each curve is a centripetal Catmull-Rom spline through points on the shape (see
 *  parsePathData for which points), with y flipped so it looks the same in the editor (y up),
 *  normalised to unit size and centred with its aspect kept (normalizeCurve). It is named after
 *  the element's inkscape:label (or id), else "<sourceName> <k>". Corners become rounded:
 *  library curves are smooth.
 *
 *  A path whose `d` is malformed keeps its segments before the error, as browsers draw it
 *  (SVG 1.1, F.2); the element is named in a warning. Throws InputError naming the element
 *  (tag, id, line) and, for path data and transforms, the character position: malformed XML, a
 *  bad `points` or `transform`, a bad `d` when strict, or no shapes at all. Nothing is returned
 *  on error, so a caller never half-imports a file. */
struct SvgImportOptions {
  bool strict = false;                          ///< a malformed `d` refuses the whole file
  std::vector<std::string>* warnings = nullptr;  ///< where the kept-in-part paths are named
  /** False: each curve keeps the file's coordinates (1/100 of its user units, y up: the
   *  inverse of curveToSvg), so curves drawn in one frame, such as an analogy's example pair
   *  A and A', stay in it. */
  bool normalize = true;
};
std::vector<LibraryCurve> importSvgText(const std::string& text, const std::string& sourceName,
                                        const SvgImportOptions& options = {});
/** importSvgText on a file; sourceName is the file's stem and errors start with its name. */
std::vector<LibraryCurve> importSvg(const std::string& path, const SvgImportOptions& options = {});

/** A standalone SVG document drawing the curve as one path of exact cubic Beziers (each spline
 *  segment converted without approximation), y flipped back to SVG's y-down, 100 user units
 *  per curve unit; the name goes into the path's inkscape:label so it comes back on import.
 *  Throws InputError for an incomplete curve. */
std::string curveToSvg(const LibraryCurve& curve);
void exportCurveSvg(const LibraryCurve& curve, const std::string& path);

}  // namespace cw::core
