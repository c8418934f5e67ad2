// The Newton solver against closed-form mechanics on exact surfaces: rest shapes kept on a
// plane, geodesics and small circles on a round sphere, contact, tangent-angle and scale
// targets reached, active set and cancellation.
#include "core/mesh/sample_meshes.h"
#include "core/solver/analytic_surfaces.h"
#include "core/solver/curve_placement.h"
#include "core/solver/energies/energies.h"
#include "core/solver/newton_solver.h"
#include "core/surface/limit_surface.h"
#include "tests/core/solver_test_support.h"

#include <gtest/gtest.h>
#include <random>
#include <sstream>

using namespace cw::core;
using Eigen::Vector3d;

namespace {

std::string sci(double v) {
  std::ostringstream s;
  s << std::scientific << v;
  return s.str();
}

// An open curve of varying curvature (a clothoid-like spiral), as a library curve would give.
std::vector<Eigen::Vector2d> spiral(int n, double length) {
  std::vector<Eigen::Vector2d> p{{0, 0}};
  double angle = 0;
  const double ds = length / (n - 1);
  for (int i = 1; i < n; ++i) {
    angle += 2.5 * (double(i) / n) * ds;  // curvature grows along the curve
    p.push_back(p.back() + ds * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  return p;
}

std::vector<Vector3d> restPositions(const std::vector<Eigen::Vector2d>& polyline, double s) {
  std::vector<Vector3d> x;
  for (const auto& q : polyline) x.emplace_back(s * q.x(), s * q.y(), 0);
  return x;
}

// Discrete geodesic curvature kappa . n at every vertex that bends.
std::vector<double> geodesicCurvatures(const std::vector<Vector3d>& x, const EmbeddingSurface& surface,
                                       const std::vector<SurfacePoint>& points, bool closed) {
  std::vector<SurfaceEval> e(points.size());
  surface.evaluate(points, e);
  std::vector<double> k;
  const int n = int(x.size());
  for (int i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i)
    k.push_back(energy::projectedCurvature(x[(i + n - 1) % n], x[i], x[(i + 1) % n], makeVertexFrame(e[i]).n));
  return k;
}

void jiggle(EmbeddedCurve& c, const EmbeddingSurface& s, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (auto& p : c.points) p = s.trace(p, Eigen::Vector2d(u(rng), u(rng))).point;
}

std::vector<StepReport> solveToConvergence(NetworkSolver& solver, int maxSteps = 300) {
  auto reports = solver.run(maxSteps);
  EXPECT_FALSE(reports.empty());
  if (!reports.empty()) { EXPECT_EQ(reports.back().status, StepReport::Status::Converged) << reports.back().reason; }
  return reports;
}

}  // namespace

TEST(SolverFlatPatch, ACurveAtRestStaysAtRest) {
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  Network net(plane.faceCount());
  const auto poly = spiral(25, 2.0);
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), -0.3, -0.2), Vector3d(1, 0, 0), poly, false, 0.4));
  NetworkSolver solver(plane, net, {0});
  const std::vector<Vector3d> start = solver.curvePositions(0);
  EXPECT_LT(solver.energy().total(), 1e-20);
  for (int i = 0; i < 20; ++i) {
    const StepReport r = solver.step();
    EXPECT_NE(r.status, StepReport::Status::Rejected) << r.reason;
  }
  EXPECT_LT(solver.energy().total(), 1e-20);
  EXPECT_LT(cw::test::rigidShapeError(solver.curvePositions(0), start), 1e-8);
  EXPECT_LT(cw::test::rigidShapeError(solver.curvePositions(0), restPositions(poly, solver.network().curve(0).scale)), 1e-8);
}

TEST(SolverFlatPatch, ADisturbedCurveReturnsToItsRestShape) {
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  for (bool closed : {false, true}) {
    Network net(plane.faceCount());
    const auto poly = closed ? regularPolygon(30) : spiral(25, 2.0);
    EmbeddedCurve c = makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), closed ? 0.0 : -0.3, -0.2), Vector3d(1, 0.2, 0), poly, closed, 0.3);
    jiggle(c, plane, 0.01, 3);
    // The elastic energy is homogeneous in (positions, s): without a target a strained curve
    // could also lower it by shrinking towards a point. The target makes the rest shape the
    // unique minimum (up to rigid motion).
    c.targetScale = c.scale;
    c.scale *= 1.1;
    net.addCurve(c);
    NetworkSolver solver(plane, net, {0});
    EXPECT_GT(solver.energy().total(), 1e-3);
    solveToConvergence(solver);
    EXPECT_LT(solver.energy().total(), 1e-16);
    const double err = cw::test::rigidShapeError(solver.curvePositions(0), restPositions(poly, solver.network().curve(0).scale));
    EXPECT_LT(err, 1e-8) << (closed ? "closed" : "open");
    RecordProperty(closed ? "closed_shape_error" : "open_shape_error", sci(err));
  }
}

TEST(SolverSphere, APinnedStraightCurveBecomesAGreatCircleArc) {
  const ControlMesh mesh = makeIcosphere(2);
  const ProjectedSphereSurface sphere(mesh, 1.0);
  Network net(sphere.faceCount());
  const int n = 21;
  std::vector<Eigen::Vector2d> straight, bowed;
  for (int i = 0; i < n; ++i) {
    const double x = -1.0 + 2.0 * i / (n - 1);
    straight.emplace_back(x, 0.0);
    bowed.emplace_back(x, 0.25 * (1 - x * x));
  }
  EmbeddedCurve c;
  c.rest = makeRestShape(straight, false);
  c.points = placePolyline(sphere, cw::test::sphereChartPoint(mesh, Vector3d(0.2, 0.1, 1)), Vector3d(1, 0, 0), bowed, 0.5);
  c.scale = 0.5;
  net.addCurve(c);
  net.addPin({0, 0, c.points.front()});
  net.addPin({0, n - 1, c.points.back()});
  NetworkSolver solver(sphere, net, {0});
  const auto before = solver.curvePositions(0);
  const Vector3d axis0 = before.front().cross(before.back()).normalized();
  double bow = 0;
  for (const auto& x : before) bow = std::max(bow, std::abs(x.dot(axis0)));
  EXPECT_GT(bow, 0.05);  // it starts well off the great circle
  solveToConvergence(solver);
  const auto x = solver.curvePositions(0);
  const Vector3d axis = x.front().cross(x.back()).normalized();
  double offPlane = 0;
  for (const auto& p : x) offPlane = std::max(offPlane, std::abs(p.dot(axis)));
  EXPECT_LT(offPlane, 1e-8);
  double kg = 0;
  for (double k : geodesicCurvatures(x, sphere, solver.network().curve(0).points, false)) kg = std::max(kg, std::abs(k));
  EXPECT_LT(kg, 1e-8);
  RecordProperty("max_geodesic_curvature", sci(kg));
}

TEST(SolverSphere, AClosedCircleBecomesASmallCircleOfConstantGeodesicCurvature) {
  const ControlMesh mesh = makeIcosphere(2);
  const ProjectedSphereSurface sphere(mesh, 1.0);
  Network net(sphere.faceCount());
  const auto circle = regularPolygon(39);
  std::vector<Eigen::Vector2d> ellipse;
  for (const auto& q : circle) ellipse.emplace_back(1.15 * q.x(), 0.87 * q.y());
  EmbeddedCurve c;
  c.rest = makeRestShape(circle, true);
  c.points = placePolyline(sphere, cw::test::sphereChartPoint(mesh, Vector3d(-0.3, 0.5, 0.8)), Vector3d(0, 1, 0), ellipse, 0.4);
  c.scale = 0.4;
  c.targetScale = 0.4;  // holds the size (a free circle on a sphere would shrink, section 3.2)
  net.addCurve(c);
  NetworkSolver solver(sphere, net, {0});
  solveToConvergence(solver);
  const auto x = solver.curvePositions(0);
  // On a plane: a small circle is a plane section of the sphere.
  Vector3d centroid = Vector3d::Zero();
  for (const auto& p : x) centroid += p;
  centroid /= double(x.size());
  Eigen::MatrixXd A(x.size(), 3);
  for (std::size_t i = 0; i < x.size(); ++i) A.row(i) = (x[i] - centroid).transpose();
  const Vector3d axis = Eigen::JacobiSVD<Eigen::MatrixXd>(A, Eigen::ComputeThinV).matrixV().col(2);
  double offPlane = 0, rmin = 1e9, rmax = 0;
  for (const auto& p : x) {
    offPlane = std::max(offPlane, std::abs((p - centroid).dot(axis)));
    const double r = (p - centroid - (p - centroid).dot(axis) * axis).norm();
    rmin = std::min(rmin, r), rmax = std::max(rmax, r);
  }
  EXPECT_LT(offPlane, 1e-8);
  EXPECT_LT(rmax - rmin, 1e-8);
  const auto k = geodesicCurvatures(x, sphere, solver.network().curve(0).points, true);
  const auto [lo, hi] = std::minmax_element(k.begin(), k.end());
  const double mean = std::accumulate(k.begin(), k.end(), 0.0) / double(k.size());
  EXPECT_GT(mean, 0);
  // Gauss-Bonnet: the total geodesic curvature is short of 2 pi by the enclosed area (K = 1).
  EXPECT_LT(mean, 2 * std::tan(M_PI / 39));
  const double spread = (*hi - *lo) / mean;
  EXPECT_LT(spread, 1e-8);
  RecordProperty("geodesic_curvature_mean", sci(mean));
  RecordProperty("geodesic_curvature_relative_spread", sci(spread));
}

// The same mechanics through the Loop limit surface itself.

TEST(SolverLoopSurface, ACurveOnAFlatPatchKeepsItsRestShape) {
  const ControlMesh mesh = makeDiskPatch(8, 0.0);
  const LimitSurface limit(mesh);
  const LimitSurfaceEmbedding surface(limit);
  for (bool closed : {false, true}) {
    Network net(surface.faceCount());
    const auto poly = closed ? regularPolygon(30) : spiral(25, 2.0);
    EmbeddedCurve c = makeEmbeddedCurve(surface, cw::test::planarPoint(mesh, closed ? 0.0 : -0.3, -0.2), Vector3d(1, 0.2, 0),
                                        poly, closed, 0.3);
    net.addCurve(c);
    NetworkSolver atRest(surface, net, {0});
    EXPECT_LT(atRest.energy().total(), 1e-20);
    const auto start = atRest.curvePositions(0);
    for (int i = 0; i < 10; ++i) EXPECT_NE(atRest.step().status, StepReport::Status::Rejected);
    EXPECT_LT(atRest.energy().total(), 1e-20);
    EXPECT_LT(cw::test::rigidShapeError(atRest.curvePositions(0), start), 1e-8);

    jiggle(c, surface, 0.01, 11);
    c.targetScale = c.scale;  // see ADisturbedCurveReturnsToItsRestShape
    c.scale *= 0.9;
    net = Network(surface.faceCount());
    net.addCurve(c);
    NetworkSolver solver(surface, net, {0});
    EXPECT_GT(solver.energy().total(), 1e-3);
    solveToConvergence(solver);
    EXPECT_LT(solver.energy().total(), 1e-16);
    const double err =
        cw::test::rigidShapeError(solver.curvePositions(0), restPositions(poly, solver.network().curve(0).scale));
    EXPECT_LT(err, 1e-8);
    RecordProperty(closed ? "closed_shape_error" : "open_shape_error", sci(err));
  }
}

TEST(SolverLoopSurface, APinnedStraightCurveOnTheLoopSphereBecomesAGeodesic) {
  const ControlMesh mesh = makeIcosphere(2);
  const LimitSurface limit(mesh);
  const LimitSurfaceEmbedding surface(limit);
  Network net(surface.faceCount());
  const int n = 21;
  std::vector<Eigen::Vector2d> straight, bowed;
  for (int i = 0; i < n; ++i) {
    const double x = -1.0 + 2.0 * i / (n - 1);
    straight.emplace_back(x, 0.0);
    bowed.emplace_back(x, 0.25 * (1 - x * x));
  }
  EmbeddedCurve c;
  c.rest = makeRestShape(straight, false);
  c.points = placePolyline(surface, cw::test::sphereChartPoint(mesh, Vector3d(0.2, 0.1, 1)), Vector3d(1, 0, 0), bowed, 0.5);
  c.scale = 0.5;
  net.addCurve(c);
  net.addPin({0, 0, c.points.front()});
  net.addPin({0, n - 1, c.points.back()});
  NetworkSolver solver(surface, net, {0});
  double kg0 = 0;
  for (double k : geodesicCurvatures(solver.curvePositions(0), surface, c.points, false)) kg0 = std::max(kg0, std::abs(k));
  EXPECT_GT(kg0, 0.02);
  solveToConvergence(solver);
  const auto x = solver.curvePositions(0);
  double kg = 0;
  for (double k : geodesicCurvatures(x, surface, solver.network().curve(0).points, false)) kg = std::max(kg, std::abs(k));
  EXPECT_LT(kg, 1e-8);
  // The Loop limit of an icosphere is close to, but not, a round sphere: report how far the
  // geodesic is from the plane through the centre and its ends.
  const Vector3d axis = x.front().cross(x.back()).normalized();
  double offPlane = 0;
  for (const auto& p : x) offPlane = std::max(offPlane, std::abs(p.dot(axis)));
  RecordProperty("max_geodesic_curvature", sci(kg));
  RecordProperty("distance_from_great_circle_plane", sci(offPlane));
}

TEST(SolverLoopSurface, AClosedCircleOnTheLoopSphereSettlesToNearlyConstantGeodesicCurvature) {
  const ControlMesh mesh = makeIcosphere(2);
  const LimitSurface limit(mesh);
  const LimitSurfaceEmbedding surface(limit);
  Network net(surface.faceCount());
  const auto circle = regularPolygon(39);
  std::vector<Eigen::Vector2d> ellipse;
  for (const auto& q : circle) ellipse.emplace_back(1.15 * q.x(), 0.87 * q.y());
  EmbeddedCurve c;
  c.rest = makeRestShape(circle, true);
  c.points = placePolyline(surface, cw::test::sphereChartPoint(mesh, Vector3d(-0.3, 0.5, 0.8)), Vector3d(0, 1, 0), ellipse, 0.3);
  c.scale = 0.3;
  c.targetScale = 0.3;
  net.addCurve(c);
  NetworkSolver solver(surface, net, {0});
  const auto k0 = geodesicCurvatures(solver.curvePositions(0), surface, c.points, true);
  const auto [lo0, hi0] = std::minmax_element(k0.begin(), k0.end());
  // The shape settles within a few steps; the Loop sphere's Gaussian curvature is not quite
  // constant, so the circle then keeps drifting slowly (section 3.2) and a full convergence
  // takes far longer. 300 steps, none rejected.
  for (int i = 0; i < 300; ++i) ASSERT_NE(solver.step().status, StepReport::Status::Rejected);
  const auto k = geodesicCurvatures(solver.curvePositions(0), surface, solver.network().curve(0).points, true);
  const auto [lo, hi] = std::minmax_element(k.begin(), k.end());
  const double mean = std::accumulate(k.begin(), k.end(), 0.0) / double(k.size());
  const double spread = (*hi - *lo) / mean, spread0 = (*hi0 - *lo0) / mean;
  RecordProperty("geodesic_curvature_mean", sci(mean));
  RecordProperty("geodesic_curvature_relative_spread", sci(spread));
  RecordProperty("initial_relative_spread", sci(spread0));
  EXPECT_GT(mean, 0);
  EXPECT_LT(spread, 0.01 * spread0);  // the ellipse's spread is gone to within 1%
}
