#pragma once
#include "core/analysis/rod_input.h"

#include <Eigen/Core>
#include <vector>

namespace cw::core {

/** Where two curves (or two far-apart parts of one curve) come within the fusing distance
 *  without an explicit junction: printed, they fuse there. */
struct RodContact {
  RodSite a, b;           ///< the closest sites on the two curves
  double distance = 0.0;  ///< centre-line distance, mm
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< midpoint of the two sites
};

struct ContactOptions {
  double fusingDistance = 0.0;  ///< 0 picks twice the rod radius (the rods touch)
  /** Along a long run of contact (curves side by side), one contact per this much arc length
   *  on the first curve; 0 picks 10 rod radii. */
  double spacing = 0.0;
  /** A run of contact that contains an explicit junction between the same two curves is the
   *  junction itself and is skipped. */
  bool skipJoined = true;
  /** Parts of one curve closer than this in arc length never count as a self-contact; 0 picks
   *  four fusing distances. */
  double minSelfArcSeparation = 0.0;
};

/** Finds the contacts of the network's curves, sorted by curve pair then arc length. Each run of
 *  touching segments gives one contact at its closest pair (more for long runs, see spacing).
 *  Throws InputError for invalid input. */
std::vector<RodContact> findContacts(const RodNetworkInput& input, const ContactOptions& options = {});

/** The contacts as two-member junctions, e.g. for "Convert contacts to connections". */
std::vector<Junction> contactsToJunctions(const std::vector<RodContact>& contacts);

}  // namespace cw::core
