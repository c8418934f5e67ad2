#pragma once
#include "views/scored_segment.h"

#include <vector>

namespace cw::core { struct StabilityReport; }

namespace cw::views {

/** The analysis's virtual edges as scored paths in model units, each lifted just above the
 *  surface: the chord between two nodes would cut through a convex surface and hide, so it is
 *  raised along the interpolated normals by a rod radius plus the sag of an arc that turns as
 *  much as the normals do. */
std::vector<ScoredSegment> virtualEdgePaths(const core::StabilityReport& report, double rodRadiusMm,
                                            double millimetresPerUnit);

/** A colour range that a few extreme scores do not wash out: from 0 to the given quantile of
 *  the scores (the rest saturate). */
double robustUpperScore(const std::vector<ScoredSegment>& segments, double quantile = 0.99);

}  // namespace cw::views
