#pragma once
#include "core/fabrication/near_misses.h"
#include "core/fabrication/solid_check.h"
#include "core/fabrication/solid_mesh.h"
#include "core/project/project.h"
#include "core/solver/embedding_surface.h"

#include <functional>
#include <map>
#include <optional>
#include <string>

namespace cw::core {

/** Defaults of the export (seed paper 000_*, sections 5.3 and 6: tubes swept along
 *  Catmull-Rom splines through the curves, one solid for SLS printing). */
inline constexpr double kDefaultVoxelsPerRadius = 5.0;  ///< voxel = radius / 5
inline constexpr double kDefaultMinFeatureMm = 0.8;     ///< a common SLS / FDM minimum wall
inline constexpr double kDefaultGapMm = 0.5;            ///< gaps below this print closed or as bridges
inline constexpr double kDefaultAdaptivity = 0.0;

/** What to print and how finely. Zeros take the project's values or the defaults. */
struct FabricationOptions {
  double modelSizeMm = 0.0;  ///< printed bounding-box diagonal of the surface (the project's model_size_mm)
  double rodRadiusMm = 0.0;  ///< tube radius at the printed size (the project's rod radius, scaled)
  std::map<int, double> curveRadiusMm;  ///< per-curve radius overrides
  double voxelMm = 0.0;                 ///< 0: the smallest radius / kDefaultVoxelsPerRadius
  double adaptivity = kDefaultAdaptivity;
  double minFeatureMm = kDefaultMinFeatureMm;
  double gapMm = kDefaultGapMm;
  int threads = 0;  ///< 0: all cores
  /** Leave the loose parts out of the solid (they would fall out of the print anyway): only
   *  the largest part is written. The report still lists them. */
  bool mainPartOnly = false;
  /** Memory the export may use; 0: three quarters of what the machine has available now. */
  double memoryBudgetBytes = 0.0;
};

/** One connected piece of the solid and the network curves in it. */
struct SolidPart {
  std::vector<int> curves;
  double volume = 0.0;  ///< mm^3
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< mm, bounding-box centre
  double extent = 0.0;  ///< mm, bounding-box diagonal
};

/** The printability report (JSON from the CLI, a panel in the GUI). Millimetres. */
struct PrintabilityReport {
  Eigen::Vector3d boxMin = Eigen::Vector3d::Zero(), boxMax = Eigen::Vector3d::Zero();
  double volume = 0.0, area = 0.0;
  std::size_t triangles = 0, vertices = 0;
  std::vector<SolidPart> parts;  ///< the main part (largest volume) first; the rest are loose
  std::vector<NearMiss> nearMisses;
  double minRodDiameter = 0.0, minFeature = 0.0, gap = 0.0;
  double voxel = 0.0, modelSize = 0.0, millimetresPerUnit = 1.0;
  int curves = 0, connections = 0;
  int attempts = 1;     ///< meshing tries until the checks passed
  int voidsFilled = 0;  ///< closed voids inside the solid, made solid
  double adaptivity = 0.0;  ///< what the accepted mesh was made with
  bool projected = true;    ///< its vertices were moved onto the exact tubes
  bool looseDropped = false;  ///< the solid holds the main part only
  std::vector<std::string> warnings;
};

struct FabricationResult {
  SolidMesh solid;  ///< mm
  SolidCheck check;
  PrintabilityReport report;
};

/** The network as one printable solid: each curve a Catmull-Rom spline through its surface
 *  points, swept with a round tube (round caps at open ends), a ball and a bridge at every
 *  connection, all united through a signed distance field and contoured; then checked (closed,
 *  manifold, outward, no self-intersection, positive volume), retried once on a shifted grid if
 *  the check fails, and reported on. `progress` gets the fraction done on the calling thread;
 *  returning false cancels (then nothing is returned). Throws InputError naming the problem
 *  for bad input (no curves, a bad size, radius or voxel, not enough memory, a solid that
 *  fails its checks). */
std::optional<FabricationResult> fabricateSolid(const Network& network, const EmbeddingSurface& surface,
                                                const ProjectParameters& parameters, const FabricationOptions& options,
                                                const std::function<bool(double)>& progress = {});

/** Memory available to this process now (bytes), from /proc/meminfo, else physical memory. */
double availableMemoryBytes();

}  // namespace cw::core
