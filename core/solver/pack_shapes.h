#pragma once
// What a packing places and how it turns them: library curves normalised to one notion of size,
// a weighted mix of them, and the direction each is laid along.
#include "core/library/curve_library.h"
#include "core/library/library_curve.h"
#include "core/surface/limit_surface.h"

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cw::core {

/** One kind of curve of a packing: a closed planar polygon, counter-clockwise, centred on its
 *  area centroid, and its share of the curves. */
struct PackShape {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;
  double weight = 1.0;
  /** The polygon's area (its scale-1 flat area). */
  double area() const;
};

/** A library curve as a packing shape: sampled with its own vertex count (or `vertices` when
 *  positive), centred on its area centroid and scaled to the area of the unit circle, so a
 *  packed curve's size (its scale) is the radius of the circle of the same area. Throws
 *  InputError naming the curve when it is open (a packing grows closed curves), cannot be
 *  sampled, or encloses no area; or for a weight that is not positive. */
PackShape packShapeFromLibrary(const LibraryCurve& curve, double weight = 1.0, int vertices = 0);

/** One entry of a mix as the CLI writes it, "NAME" or "NAME:WEIGHT" (weight 1 by default; the
 *  last colon splits). Throws InputError for an empty name or a weight that is not a positive
 *  number. */
std::pair<std::string, double> parseMixEntry(const std::string& text);

/** The shapes of a mix, each name looked up in `library` first and then among the presets,
 *  without regard to case; library curves keep their own vertex count, presets take
 *  `presetVertices` when positive. Throws InputError for an unknown name (listing the names
 *  there are), an empty library with no such preset, or a curve packShapeFromLibrary refuses. */
std::vector<PackShape> packShapesByName(const CurveLibrary& library,
                                        const std::vector<std::pair<std::string, double>>& mix, int presetVertices);

/** Circles as the packing has always placed them: the regular polygon of radius 1. */
PackShape circleShape(int vertices);

/** Which shape each of `count` curves is: counts in proportion to the weights (largest
 *  remainders, ties to the earlier shape), in an order shuffled by `seed`. Throws InputError
 *  for no shapes, or a weight that is not a positive number. */
std::vector<int> assignShapes(std::span<const PackShape> shapes, int count, std::uint64_t seed);

enum class PackOrientation {
  Fixed,      ///< every curve's x axis along one world direction, projected into its tangent plane
  Random,     ///< turned by a random angle about the normal (from the seed)
  Curvature,  ///< along the direction of largest absolute principal curvature (Fixed at umbilics)
};

/** "random", "fixed" or "curvature" (any case); InputError naming the word otherwise. */
PackOrientation packOrientationFromName(const std::string& name);
const char* packOrientationName(PackOrientation o);

/** The unit tangent along which a curve centred at `p` lays its x axis: `fixed` projected into
 *  the tangent plane (the world axis farthest from the normal where `fixed` is within 25
 *  degrees of it), turned by `angle` radians about the normal for Random, or the principal
 *  direction for Curvature. */
Eigen::Vector3d packDirection(const LimitSurface& surface, const SurfacePoint& p, PackOrientation orientation,
                              const Eigen::Vector3d& fixed, double angle);

/** The unit principal direction of largest absolute normal curvature at `p` and that
 *  curvature; the direction is zero at an umbilic (the two curvatures within 1% of the larger
 *  one). From the first and second fundamental forms of the limit surface. */
std::pair<Eigen::Vector3d, double> principalDirection(const LimitSurface& surface, const SurfacePoint& p);

}  // namespace cw::core
