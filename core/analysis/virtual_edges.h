#pragma once
#include "core/analysis/modal_analysis.h"
#include "core/analysis/rod_energy.h"

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace cw::core {

/** A pair of rod nodes on different curves (or far apart along one curve) closer than the search
 *  radius: a link of the network's dual structure whose deformation shows where curves move
 *  against each other (section 5.2 of the seed paper). */
struct VirtualEdge {
  int a = -1, b = -1;     ///< rod nodes
  double length = 0.0;    ///< Euclidean rest length |x_b - x_a|, mm
  double geodesic = 0.0;  ///< l_gd, geodesic rest distance on the surface, mm (>= length)
};

struct VirtualEdgeOptions {
  double radius = 0.0;  ///< search radius, mm; must be positive
  /** Two nodes of one curve are linked only when their distance along the curve is at least
   *  this many times their Euclidean distance (neighbouring turns of a spiral, not neighbours
   *  along the curve, nor across a small loop). */
  double sameCurveArcRatio = 3.0;
};

/** One end of a geodesic query: where the node sits on its input curve and its 3D position. */
struct GeodesicEnd {
  RodSite site;
  Eigen::Vector3d position;
};

/** A source node and the nodes it needs geodesic distances to. */
struct GeodesicQuery {
  GeodesicEnd source;
  std::vector<GeodesicEnd> targets;
  std::vector<double> distances;  ///< filled in: one per target, mm
};

/** Fills in the distances of a batch of queries: the hook for the heat method on the limit
 *  surface. Getting the whole batch lets an implementation share one solve among sources that
 *  are far apart. Returns false when `progress` (fraction of the batch done) asks to stop. */
using GeodesicDistances = std::function<bool(std::vector<GeodesicQuery>& queries, const AnalysisProgress& progress)>;

/** Distances from one source at a time, as a GeodesicDistances (one call per query). */
using PerSourceDistances =
    std::function<void(const GeodesicEnd& source, std::span<const GeodesicEnd> targets, std::span<double> out)>;
GeodesicDistances perSource(PerSourceDistances distances);

/** Straight-line distances (what findVirtualEdges uses when no geodesics are given). */
GeodesicDistances euclideanDistances();
/** Great-circle distances on a sphere (points are projected onto it). */
GeodesicDistances sphereDistances(const Eigen::Vector3d& center, double radius);

/** All virtual edges within the radius, sorted by (a, b). A geodesic distance below the
 *  Euclidean one (an approximate geodesic) is raised to it. Throws InputError for a
 *  non-positive radius or ratio, or a non-finite or negative geodesic distance. std::nullopt when
 *  `progress` asks to stop. */
std::optional<std::vector<VirtualEdge>> findVirtualEdges(const RodModel& model, const VirtualEdgeOptions& options,
                                                         const GeodesicDistances& geodesics = {},
                                                         const AnalysisProgress& progress = {});

/** Rate of strain of a virtual edge along a mode at rest, eq. (14):
 *  (x_b - x_a) . (u_b - u_a) / (|x_b - x_a| l_gd), with u the mode's nodal displacements. */
double strainRate(const VirtualEdge& edge, const std::vector<Eigen::Vector3d>& nodeRest,
                  const std::vector<Eigen::Vector3d>& displacement);

/** Strain of a virtual edge in a deformed state, eq. (13): (|x_b - x_a| - |xbar_b - xbar_a|) / l_gd. */
double edgeStrain(const VirtualEdge& edge, const RodState& state);

/** How a mode is scaled before eq. (14) is applied to it. */
enum class ModeScaling {
  /** To the same elastic energy, 1 N mm (u^T K u / 2 = 1): a score is the strain of that edge
   *  when the structure deforms along the mode storing 1 N mm, so a stiffer design scores lower
   *  (as 1 / sqrt(eigenvalue)). Comparable between designs: the default. */
  UnitEnergy,
  /** To 1 mm mass-weighted RMS nodal displacement (as ModalAnalysis stores them), the seed
   *  paper's unit eigenvectors: a score then depends on the modes' shapes only, not on how
   *  stiff they are. */
  UnitDisplacement,
};

/** Weakness scores: for each virtual edge the largest |strain rate| over the modes, which mode
 *  gave it, and per node the largest score of its virtual edges. */
struct VirtualEdgeScores {
  std::vector<double> edge;
  std::vector<int> mode;
  std::vector<double> node;
  double peak = 0.0;  ///< largest edge score
  double mean = 0.0;  ///< mean of the per-edge scores
};
VirtualEdgeScores scoreVirtualEdges(const RodModel& model, const std::vector<VirtualEdge>& edges,
                                    const ModalAnalysis& modes, ModeScaling scaling = ModeScaling::UnitEnergy);

/** A place where the network should be strengthened: the top virtual edge of its neighbourhood. */
struct WeakSpot {
  int edge = -1;  ///< index into the virtual edges
  double score = 0.0;
  int mode = -1;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();  ///< the edge's midpoint
  RodSite a, b;  ///< its two ends on the input curves: where a new connection would go
};

/** The `count` highest-scoring virtual edges whose midpoints lie at least `separation` apart
 *  (the best of each neighbourhood), highest first. */
std::vector<WeakSpot> rankWeakSpots(const RodModel& model, const std::vector<VirtualEdge>& edges,
                                    const VirtualEdgeScores& scores, int count, double separation);

}  // namespace cw::core
