#pragma once
// Small rod networks for the structural-analysis tests, built from closed-form curves.
#include "core/analysis/rod_input.h"

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace cw::test {

using cw::core::Junction;
using cw::core::Polyline3;
using cw::core::RodNetworkInput;
using cw::core::RodSite;

inline Polyline3 straightLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int points) {
  Polyline3 p;
  for (int i = 0; i < points; ++i) p.points.push_back(a + (b - a) * (double(i) / (points - 1)));
  return p;
}

/** Circle of `points` points about `center` in the plane normal to `axis`, starting along `start`
 *  (projected into that plane). */
inline Polyline3 circle(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius, int points,
                        Eigen::Vector3d start = Eigen::Vector3d::Zero()) {
  const Eigen::Vector3d n = axis.normalized();
  if (start.squaredNorm() == 0 || std::abs(start.normalized().dot(n)) > 0.99)
    start = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = (start - start.dot(n) * n).normalized(), v = n.cross(u);
  Polyline3 p;
  p.closed = true;
  for (int i = 0; i < points; ++i) {
    const double a = 2.0 * M_PI * i / points;
    p.points.push_back(center + radius * (std::cos(a) * u + std::sin(a) * v));
  }
  return p;
}

inline Polyline3 helix(double radius, double pitch, double turns, int points) {
  Polyline3 p;
  for (int i = 0; i < points; ++i) {
    const double a = 2.0 * M_PI * turns * i / (points - 1);
    p.points.push_back({radius * std::cos(a), radius * std::sin(a), pitch * a / (2.0 * M_PI)});
  }
  return p;
}

/** Point on a sphere from latitude and longitude in degrees. */
inline Eigen::Vector3d spherePoint(double radius, double latDeg, double lonDeg) {
  const double la = latDeg * M_PI / 180.0, lo = lonDeg * M_PI / 180.0;
  return radius * Eigen::Vector3d(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
}

/** Arc of the meridian at `lonDeg` from latitude a to b, with surface normals. */
inline Polyline3 meridian(double radius, double lonDeg, double latA, double latB, int points) {
  Polyline3 p;
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3d x = spherePoint(radius, latA + (latB - latA) * i / (points - 1), lonDeg);
    p.points.push_back(x);
    p.normals.push_back(x.normalized());
  }
  return p;
}

/** Latitude circle at `latDeg`, starting at longitude 0, with surface normals. */
inline Polyline3 parallel(double radius, double latDeg, int points) {
  Polyline3 p;
  p.closed = true;
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3d x = spherePoint(radius, latDeg, 360.0 * i / points);
    p.points.push_back(x);
    p.normals.push_back(x.normalized());
  }
  return p;
}

/** Arc length along a `parallel` curve (a regular polygon) to longitude lonDeg. */
inline double parallelArc(const RodNetworkInput& in, int curve, double lonDeg) {
  return in.curveLength(curve) * lonDeg / 360.0;
}

/** The inset example of section 5.2: two hemispherical grids (parallels at +-12, 40, 65 and 80
 *  degrees, eight meridians from the rim ring to the top ring, rigid junctions at every crossing)
 *  on a sphere of radius 40 mm, joined only by one short meridian at longitude 0 that crosses
 *  the 24-degree gap between the rims. */
struct Hemispheres {
  RodNetworkInput input;
  double radius = 40.0;
  int joining = -1;           ///< index of the joining curve
  std::vector<int> upper, lower;  ///< curve indices of each half
};

inline Hemispheres twoHemispheres() {
  Hemispheres h;
  RodNetworkInput& in = h.input;
  in.rodRadius = 0.5;
  const double lats[] = {12.0, 40.0, 65.0, 80.0};
  for (const double sign : {1.0, -1.0}) {
    std::vector<int>& half = sign > 0 ? h.upper : h.lower;
    const int first = static_cast<int>(in.curves.size());
    for (double lat : lats) {
      half.push_back(static_cast<int>(in.curves.size()));
      in.curves.push_back(parallel(h.radius, sign * lat, 480));
    }
    for (int m = 0; m < 8; ++m) {
      half.push_back(static_cast<int>(in.curves.size()));
      in.curves.push_back(meridian(h.radius, 45.0 * m, sign * lats[0], sign * lats[3], 137));
    }
    for (int m = 0; m < 8; ++m)
      for (int p = 0; p < 4; ++p) {
        const int mc = first + 4 + m, pc = first + p;
        const double tm = in.curveLength(mc) * (lats[p] - lats[0]) / (lats[3] - lats[0]);
        in.junctions.push_back({{{mc, tm}, {pc, parallelArc(in, pc, 45.0 * m)}}});
      }
  }
  h.joining = static_cast<int>(in.curves.size());
  in.curves.push_back(meridian(h.radius, 0.0, -lats[0], lats[0], 49));
  // The joining curve ends in the lon-0 rim junctions of both halves (meridian 0 of each half
  // and its rim ring): upper rim junction is junction 0, lower rim junction is junction 32.
  in.junctions[0].members.push_back({h.joining, in.curveLength(h.joining)});
  in.junctions[32].members.push_back({h.joining, 0.0});
  return h;
}

/** Longitude in degrees, in (-180, 180], of a point on the sphere about the origin. */
inline double longitudeOf(const Eigen::Vector3d& x) { return std::atan2(x.y(), x.x()) * 180.0 / M_PI; }

/** A mixed network for derivative checks: a helix, a tilted circle and a straight rod, joined by
 *  junctions with offsets (the sites are not at one point), a three-member junction and a
 *  one-member anchor at the rod's free end. */
inline RodNetworkInput derivativeNetwork() {
  RodNetworkInput in;
  in.rodRadius = 0.4;
  in.curves.push_back(helix(6.0, 5.0, 1.25, 60));                                             // 0
  in.curves.push_back(circle({0, 0, 3}, {0.2, 0.1, 1}, 6.3, 48));                             // 1
  in.curves.push_back(straightLine({-8, -8, 1}, {8, 7, 5}, 30));                              // 2
  const double l0 = in.curveLength(0), l1 = in.curveLength(1), l2 = in.curveLength(2);
  in.junctions.push_back({{{0, 0.31 * l0}, {1, 0.22 * l1}}});
  in.junctions.push_back({{{0, 0.72 * l0}, {1, 0.64 * l1}, {2, 0.5 * l2}}});
  in.junctions.push_back({{{2, l2}}});
  return in;
}

}  // namespace cw::test
