#pragma once
#include "core/analysis/rod_statics.h"
#include "core/analysis/virtual_edges.h"

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace cw::core {

/** std::thread::hardware_concurrency(), or 1 when that is unknown. */
int hardwareThreadCount();

struct ProbeOptions {
  int loadCount = 1000;  ///< number of load cases (capped at the number of loadable nodes)
  double force = 0.1;    ///< N, pressing along the inward surface normal
  /** Supported nodes; empty picks defaultSupports(model, up, supportFraction). */
  std::vector<int> supports{};
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double supportFraction = 0.05;
  /** Residual forces below 1e-6 of the load are far below anything that changes a peak strain. */
  StaticOptions statics{.tolerance = 1e-6};
  /** Load cases solved at once, each on its own thread (the calling one among them; at most
   *  one per load case). The result does not depend on it. */
  int threads = hardwareThreadCount();
};

/** One load case: a concentrated force at a node and the peak relative displacement it caused. */
struct ProbeSample {
  int node = -1;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double peak = 0.0;   ///< max over virtual edges of |strain|, eq. (13)
  int peakEdge = -1;   ///< the virtual edge where it occurred
  bool converged = false;
  int iterations = 0;
};

/** Probing as in section 6.3 of the seed paper, for comparing designs before and after edits. */
struct ProbeResult {
  std::vector<ProbeSample> samples;
  double averagePeak = 0.0;  ///< mean over load cases of the per-case peak
  double peak = 0.0;         ///< largest per-case peak
  int peakSample = -1;
  int unconverged = 0;       ///< load cases whose equilibrium solve did not converge (still counted)
  std::vector<int> supports{};
};

/** Loads each of up to loadCount nodes in turn (free, unsupported nodes spread evenly over the
 *  model by farthest-point sampling) with a dead force of the given size along the inward
 *  normal (the input's surface normal, or else pointing at the model's centroid), solves each to
 *  its nonlinear static equilibrium on the supported network, and measures the relative
 *  displacement of eq. (13) on the virtual edges. Load cases are independent and run on
 *  options.threads threads; the samples come in the order of probeLocations, and equal those of
 *  a single-threaded run bit for bit.
 *
 *  `progress` is called on the calling thread only, with non-decreasing fractions of the load
 *  cases done (in-flight ones counted by their Newton iterations), at least once per Newton
 *  iteration of the calling thread's own load cases and every few milliseconds while it waits
 *  for the other threads. When it returns false, every thread stops at its next Newton
 *  iteration and probeNetwork returns std::nullopt once they all have.
 *
 *  Throws InputError for bad options (threads < 1 among them) or supports that do not hold the
 *  network. An exception in a load case (or from `progress`) stops all threads and is rethrown
 *  once they have stopped; of several, the one of the earliest load case. */
std::optional<ProbeResult> probeNetwork(const RodModel& model, const std::vector<VirtualEdge>& edges,
                                        const ProbeOptions& options = {}, const AnalysisProgress& progress = {});

/** The nodes probeNetwork loads, in order: farthest-point samples of the free nodes that are not
 *  supported, starting from the highest along `up`. */
std::vector<int> probeLocations(const RodModel& model, const std::vector<int>& supports, int count,
                                const Eigen::Vector3d& up);

}  // namespace cw::core
