#pragma once
// Internal to core/surface: basis of OpenSubdiv's 18-point quartic Gregory triangle with exact
// derivatives. OpenSubdiv 3.5 differentiates the rational blend of the interior points as if
// its weights were constants, so its first derivatives are off by up to 1e-2 in end caps.

namespace cw::core::detail {

/** Weights of the 18 Gregory points (OpenSubdiv's order: five per corner, then three edge
 *  points) at normalised patch coordinates (s, t), with first and second derivatives. */
void gregoryTriangleBasis(double s, double t, double w[18], double ws[18], double wt[18], double wss[18],
                          double wst[18], double wtt[18]);

}  // namespace cw::core::detail
