#pragma once
// Small rod networks for the structural-analysis tests, built from closed-form curves.
#include "core/analysis/rod_input.h"

#include <Eigen/Geometry>
#include <cmath>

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
