#pragma once
#include "core/library/library_curve.h"

#include <string>
#include <vector>

namespace cw::core {

/** Names of the built-in curves, in menu order: Circle, Ellipse, Euler spiral, S-scroll,
 *  Teardrop, Heart, Milk bottle, Rose, Wave, Zig-zag leaf. */
const std::vector<std::string>& presetNames();

/** A built-in curve, normalised (unit size, centred), named after the preset. The shapes cover
 *  the paper's figures: circles and ellipses, clothoids, scrolls, teardrops, hearts, the milk
 *  bottle, a looped rose, waves and serrated leaves. Throws InputError for an unknown name
 *  (the message lists the known ones). */
LibraryCurve makePreset(const std::string& name);

/** Every preset, in presetNames() order. */
std::vector<LibraryCurve> allPresets();

}  // namespace cw::core
