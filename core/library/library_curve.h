#pragma once
#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace cw::core {

/** How a library curve's control points define its shape. */
enum class SplineType {
  BSpline,     ///< uniform cubic B-spline: C2, approximates its control points
  CatmullRom,  ///< centripetal Catmull-Rom: C1, passes through its control points
};

/** The file and CLI name of a spline type: "bspline" or "catmull-rom". */
const char* splineTypeName(SplineType type);
/** Parses splineTypeName(); throws InputError for anything else. */
SplineType splineTypeFromName(const std::string& name);

/** Samples per curve unless the designer changes it: a circle then has 39 vertices, i.e.
 *  39 x 2 surface coordinates + 1 scale = 79 solver DOFs, as in the paper's timings. */
inline constexpr int kDefaultSampleCount = 39;
inline constexpr int kMinSampleCount = 3;
inline constexpr int kMaxSampleCount = 5000;

/** A planar example curve of the library, in the 2D editor's frame (y up). Open or closed,
 *  it may self-intersect. While being edited it may have too few control points to form a
 *  curve (see isComplete()); such a curve is kept and saved but cannot be sampled. */
struct LibraryCurve {
  std::string name;
  bool closed = false;
  SplineType spline = SplineType::CatmullRom;
  std::vector<Eigen::Vector2d> controlPoints;
  int sampleCount = kDefaultSampleCount;

  /** Control points needed before the curve has a shape: 2 open, 3 closed. */
  int minimumControlPoints() const { return closed ? 3 : 2; }
  bool isComplete() const { return static_cast<int>(controlPoints.size()) >= minimumControlPoints(); }
  bool operator==(const LibraryCurve&) const = default;
};

/** Throws InputError naming the curve and the problem: empty name, a non-finite control
 *  point, or a sample count outside [kMinSampleCount, kMaxSampleCount]. Too few control points
 *  is not an error (a curve being drawn). */
void validateCurve(const LibraryCurve& curve);

/** Scales and translates the control points so their bounding box is centred on the origin
 *  and its larger side is 1 (aspect kept). Does nothing to a curve whose points all coincide. */
void normalizeCurve(LibraryCurve& curve);

/** The piecewise-cubic shape of a complete curve. Segment k covers parameter t in [k, k+1];
 *  an open curve with m points has m-1 segments (phantom end points 2p0-p1 and
 *  2p[m-1]-p[m-2] make it start at p0 and end at p[m-1]; an open B-spline so has the natural
 *  end condition, zero curvature at its ends), a closed one has m. */
class SplineShape {
public:
  /** Throws InputError when the curve is not complete. */
  explicit SplineShape(const LibraryCurve& curve);

  int segmentCount() const { return static_cast<int>(segments_.size()); }
  bool closed() const { return closed_; }
  /** Position at t in [0, segmentCount()]; t is clamped. */
  Eigen::Vector2d point(double t) const;
  /** Derivative with respect to t. */
  Eigen::Vector2d tangent(double t) const;
  /** The segment as a cubic Bezier (exact): start, two handles, end. */
  std::array<Eigen::Vector2d, 4> bezier(int segment) const;

private:
  /** Power basis a + b u + c u^2 + d u^3, u in [0, 1]. */
  struct Cubic {
    Eigen::Vector2d a, b, c, d;
  };
  void locate(double t, int& segment, double& u) const;

  std::vector<Cubic> segments_;
  bool closed_ = false;
};

}  // namespace cw::core
