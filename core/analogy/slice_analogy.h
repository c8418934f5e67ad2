#pragma once
// Slice Analogies (seed paper 002_*, section 4): a mesh reshaped by an example pair. The
// (refined) mesh is cut into families of slice curves, each slice B filtered into B' by Curve
// Analogies with the example A : A', and the mesh moved to follow (eq. 1 and 2).
#include "core/analogy/curve_analogy.h"
#include "core/analogy/mesh_slices.h"

#include <functional>
#include <vector>

namespace cw::core {

struct SliceAnalogyOptions {
  std::vector<SliceFamily> families;
  /** Loop subdivision steps before slicing, so the deformation has vertices to move. */
  int level = 2;
  /** The example's arc length on the surface: A and A' are scaled by one factor to it (0: a
   *  quarter of the mesh's bounding-box diagonal). */
  double exampleLength = 0;
  /** The radius of influence r_c of every slice (0: half of each family's plane spacing; for
   *  rotating planes, at the mean distance from the axis; for silhouettes, 1/20 of the
   *  bounding-box diagonal). */
  double radius = 0;
  /** Spacing 0 here means 1/100 of the example's length on the surface; the normal side is
   *  kept by default (bumps stay bumps). */
  AnalogyOptions analogy = defaultAnalogy();
  /** One flag per vertex of the input mesh (empty: everywhere). Slices are cut to the region
   *  and only its vertices move; refined vertices belong where the refined flag is >= 1/2. */
  std::vector<char> region;
  int threads = 1;

  static AnalogyOptions defaultAnalogy() {
    AnalogyOptions o;
    o.keepNormalSide = true;
    return o;
  }
};

/** One slice before and after the analogy, on the surface (drawn before the change is applied). */
struct SliceCurve {
  std::vector<Eigen::Vector3d> before, after;
  bool closed = false;
  int family = 0;
};

struct SliceAnalogyResult {
  ControlMesh refined;   ///< the mesh sliced (the input refined `level` times)
  ControlMesh deformed;  ///< the same connectivity, moved
  std::vector<SliceCurve> curves;
  int slices = 0;        ///< slices cut
  int skipped = 0;       ///< of them, too short for a neighbourhood (fewer than 2w + 1 samples)
  int moved = 0;         ///< vertices moved
  double largestMove = 0;
  bool cancelled = false;  ///< progress returned false: nothing else is set
  /** Wall seconds of each phase: refinement, slicing, the analogies, the deformation (with
   *  the check of the result). */
  double refineSeconds = 0, sliceSeconds = 0, filterSeconds = 0, deformSeconds = 0;
};

/** Checks the options and the example before any work: A and A' with as many points, a valid
 *  level (0 to 4), a positive or zero radius and example length, a region of the mesh's size.
 *  Throws InputError naming the problem. */
void checkSliceAnalogy(const ControlMesh& mesh, const Polyline2& a, const Polyline2& aPrime, const SliceAnalogyOptions& o);

/** The whole pipeline. `progress` gets the fraction done (from the calling thread) and may
 *  return false to cancel. Throws InputError (nothing computed is kept) for bad options, a
 *  family that misses the mesh or the region, no slice long enough, or a deformed mesh that is
 *  no longer valid. */
SliceAnalogyResult applySliceAnalogy(const ControlMesh& mesh, const Polyline2& a, const Polyline2& aPrime,
                                     const SliceAnalogyOptions& options,
                                     const std::function<bool(double)>& progress = {});

/** The region flags carried through `levels` Loop refinements of `mesh`: the indicator is
 *  subdivided like the positions, and a refined vertex is in where it is at least 1/2. */
std::vector<char> refineRegion(const ControlMesh& mesh, const std::vector<char>& region, int levels);

}  // namespace cw::core
