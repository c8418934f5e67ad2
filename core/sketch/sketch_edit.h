#pragma once
// Editing a sketch (seed paper 001_*, sections 3.1, 3.3, 4.1 and 4.2). Every operation is a
// pure function: the old sketch in, the new one out, so the workstation, the CLI and the
// tests share them. After a curve changes, the curves connected to it adapt so that every
// connection still meets; an operation that cannot keep them throws InputError.
#include "core/sketch/sketch.h"
#include "core/sketch/sketch_fit.h"

#include <vector>

namespace cw::core {

/** How far a change spreads (section 3.3). Local: the curves crossing the changed curve
 *  adapt only up to their next connection points (or ends), which stay put. Global: the
 *  adaptation propagates recursively through the network; only free curve ends stay put. */
enum class AdaptMode { Local, Global };

/** Makes the curves connected to `changed` (whose new shapes are final) meet them again,
 *  keeping their shape details (the smallest change of the second derivative). `adapted`,
 *  when given, receives the curves that moved. Throws InputError naming a curve that cannot
 *  reach its new connection point. */
Sketch adaptSketch(Sketch sketch, const std::vector<int>& changed, AdaptMode mode, std::vector<int>* adapted = nullptr);

/** Translates a curve; its partners adapt. */
Sketch moveCurve(const Sketch& sketch, int curve, const Eigen::Vector3d& offset, AdaptMode mode);
/** Appends a translated copy of a curve, connected to nothing. */
Sketch copyCurve(const Sketch& sketch, int curve, const Eigen::Vector3d& offset);
/** Mirrors a curve about a plane in place (partners adapt), or appends its mirror image. */
Sketch mirrorCurve(const Sketch& sketch, int curve, const Plane& plane, bool copy, AdaptMode mode);
/** Removes a curve and its connections; later curves move down by one. */
Sketch deleteCurve(const Sketch& sketch, int curve);

/** The flat iron (section 4.1): one step of smoothing (positive strength) or sharpening
 *  (negative) around parameter `center`, fading to nothing at `halfWidth` parameter units
 *  either side; only the control points whose influence lies inside that interval move. */
struct IronStep {
  double center = 0;
  double halfWidth = 2;
  double strength = 0.25;  ///< at most kMaxIronStrength in magnitude
};
inline constexpr double kMaxIronStrength = 0.5;
Sketch ironCurve(const Sketch& sketch, int curve, const IronStep& step, AdaptMode mode);

/** The strength of the iron's k-th step while the button is held: decays geometrically. */
double ironStrength(double initial, int step);
/** The interval's half width for a pointer `distance` away from the curve (model units):
 *  grows with the distance when asked, from `base` parameter units. */
double ironHalfWidth(const SketchCurve& curve, double base, double distance, bool grow);

/** The dragger (section 4.2): moves the point at parameter `grab` to `target`, changing only
 *  the curve between parameters t0 and t1 (chosen by pointing at them). Narrow influence
 *  gives a peak, wide a smooth dent. */
enum class DragInfluence { Narrow, Wide };
struct DragRequest {
  double t0 = 0, t1 = 1, grab = 0.5;
  Eigen::Vector3d target{0, 0, 0};
  DragInfluence influence = DragInfluence::Wide;
};
Sketch dragCurve(const Sketch& sketch, int curve, const DragRequest& request, AdaptMode mode);

/** The sketch with a curve's spans doubled (the same shape); its connection parameters follow. */
Sketch refineSketchCurve(Sketch sketch, int curve);

/** Throws InputError unless `curve` names one of the sketch's curves. */
void checkCurveIndex(const Sketch& sketch, int curve);

}  // namespace cw::core
