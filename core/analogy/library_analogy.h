#pragma once
// Curve Analogies on library curves: the example pair and the target are library curves (the
// 2D editor's, or SVG files), B' becomes a new one. Also the example pairs shipped with the
// presets (seed paper 002_*, figures 1 and 2: spikes, smoothing).
#include "core/analogy/curve_analogy.h"
#include "core/library/library_curve.h"

#include <string>
#include <utility>
#include <vector>

namespace cw::core {

/** A and A' sampled at the same spline parameters (their correspondence), densely. Throws
 *  InputError unless both are complete, equally closed and have as many control points. */
std::pair<Polyline2, Polyline2> examplePolylines(const LibraryCurve& a, const LibraryCurve& aPrime);

/** A complete curve sampled densely (a closed one's first point repeated at its end). */
Polyline2 analogyTarget(const LibraryCurve& b);

/** B' of the library curve B by the pair A : A', as a new cubic B-spline on its
 *  samples named "<B> analogy" (closed as B is). Spacing 0 means 1/100 of A's length. The
 *  analogy's samples go to `detail` when given. Throws InputError as applyCurveAnalogy does. */
LibraryCurve analogyOfCurve(const LibraryCurve& a, const LibraryCurve& aPrime, const LibraryCurve& b,
                            AnalogyOptions options = {}, AnalogyResult* detail = nullptr);

/** The shipped example pairs, in menu order: "Smoothing" (a wavy line and the same line
 *  straight) and "Spikes" (a straight line and the same line with eight sharp spikes). */
const std::vector<std::string>& analogyExampleNames();

/** An example pair, A then A' (named "<name> A" and "<name> A'"), with as many control points,
 *  in one frame (not normalised: A' keeps its size relative to A). Throws InputError for an
 *  unknown name, listing the known ones. */
std::pair<LibraryCurve, LibraryCurve> makeAnalogyExample(const std::string& name);

}  // namespace cw::core
