// Intersections and contact (section 3.3) and the editing objectives (section 3.4): curves
// pulled through each other never cross, contact springs, tangent angles and scale targets
// reach their goals; plus the solver's active set, cancellation and failure contracts.
#include "core/mesh/sample_meshes.h"
#include "core/solver/analytic_surfaces.h"
#include "core/solver/collision.h"
#include "core/solver/curve_placement.h"
#include "core/solver/energies/energies.h"
#include "core/solver/newton_solver.h"
#include "core/solver/pack_sphere.h"
#include "core/project/project.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "tests/core/solver_test_support.h"
#include "tests/test_paths.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <gtest/gtest.h>
#include <random>
#include <sstream>

using namespace cw::core;
using Eigen::Vector3d;

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

// Independent of the solver's own distance code: exact predicates and exact arithmetic.
struct CrossingCheck {
  bool crossed = false;      // some edge of one curve intersects an edge of the other (2D, exact)
  bool tooClose = false;     // some pair closer than d_min (3D, exact squared distance)
  bool inside = false;       // a vertex of one closed curve inside the other
};

CrossingCheck checkCurves(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b, double dMin) {
  CrossingCheck c;
  auto seg2 = [](const Vector3d& p, const Vector3d& q) { return Epick::Segment_2({p.x(), p.y()}, {q.x(), q.y()}); };
  auto seg3 = [](const Vector3d& p, const Vector3d& q) {
    return Epeck::Segment_3({p.x(), p.y(), p.z()}, {q.x(), q.y(), q.z()});
  };
  const Epeck::FT dMin2 = Epeck::FT(dMin) * Epeck::FT(dMin);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vector3d &a0 = a[i], &a1 = a[(i + 1) % a.size()], &b0 = b[j], &b1 = b[(j + 1) % b.size()];
      if (CGAL::do_intersect(seg2(a0, a1), seg2(b0, b1))) c.crossed = true;
      // Cheap exact-predicate prefilter on the boxes, then the exact distance.
      if ((a0 - b0).norm() > 4 * dMin + (a1 - a0).norm() + (b1 - b0).norm()) continue;
      if (CGAL::squared_distance(seg3(a0, a1), seg3(b0, b1)) < dMin2) c.tooClose = true;
    }
  std::vector<Epick::Point_2> pa, pb;
  for (const auto& p : a) pa.emplace_back(p.x(), p.y());
  for (const auto& p : b) pb.emplace_back(p.x(), p.y());
  for (const auto& p : pa)
    if (CGAL::bounded_side_2(pb.begin(), pb.end(), p, Epick()) != CGAL::ON_UNBOUNDED_SIDE) c.inside = true;
  for (const auto& p : pb)
    if (CGAL::bounded_side_2(pa.begin(), pa.end(), p, Epick()) != CGAL::ON_UNBOUNDED_SIDE) c.inside = true;
  return c;
}

std::string sci(double v) {
  std::ostringstream s;
  s << std::scientific << v;
  return s.str();
}

void jiggle(EmbeddedCurve& c, const EmbeddingSurface& s, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (auto& p : c.points) p = s.trace(p, Eigen::Vector2d(u(rng), u(rng))).point;
}

Vector3d pointAt(const std::vector<Vector3d>& x, const RestShape& rest, double t) {
  const CurveLocation l = locateOnCurve(rest, t);
  return (1 - l.weight) * x[rest.edgeStart(l.edge)] + l.weight * x[rest.edgeEnd(l.edge)];
}

}  // namespace

TEST(SolverIntersections, CurvesPulledThroughEachOtherNeverCross) {
  ControlMesh mesh = makeDiskPatch(10, 0.0);
  mesh.vertices *= 2.0;
  const PlanarMeshSurface plane(mesh);
  Network net(plane.faceCount());
  NetworkParameters p;
  p.rodRadius = 0.02;  // d_min = 0.01
  p.dMax = 0.04;
  net.setParameters(p);
  const auto circle = regularPolygon(20);
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(mesh, -0.2, 0.0), Vector3d(1, 0, 0), circle, true, 0.15));
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(mesh, 0.2, 0.0), Vector3d(1, 0, 0), circle, true, 0.15));
  // Every vertex of each circle is dragged toward a rigidly moved copy of the circle, head-on
  // through the other circle and beyond, then back, as a user would drag it: the targets move
  // every iteration, five times there and back.
  std::vector<std::pair<int, Vector3d>> anchors;  // (curve, start position) per vertex
  for (int c = 0; c < 2; ++c) {
    NetworkSolver probe(plane, net, {});
    for (const Vector3d& x : probe.curvePositions(c)) anchors.emplace_back(c, x);
  }
  auto targets = [&](int it) {
    const double u = (it % 200) / 100.0;
    const double phase = u < 1 ? u : 2 - u;  // there and back, five times
    std::vector<Pull> pulls;
    for (std::size_t i = 0; i < anchors.size(); ++i) {
      const int c = anchors[i].first, v = int(i % 20);
      const double shift = (c == 0 ? 0.6 : -0.6) * phase;
      pulls.push_back({c, net.curve(c).rest.arcLength[v], anchors[i].second + Vector3d(shift, 0, 0)});
    }
    return pulls;
  };
  net.setPulls(targets(0));
  NetworkSolver solver(plane, net, {0, 1});
  double closest = 1e9;
  int accepted = 0;
  for (int it = 0; it < 1000; ++it) {
    solver.setPulls(targets(it));
    const StepReport r = solver.step();
    if (r.status == StepReport::Status::Accepted) ++accepted;
    const auto a = solver.curvePositions(0), b = solver.curvePositions(1);
    for (const auto& x : a) ASSERT_TRUE(x.allFinite());
    const CrossingCheck c = checkCurves(a, b, p.dMin());
    ASSERT_FALSE(c.crossed) << "iteration " << it;
    ASSERT_FALSE(c.tooClose) << "iteration " << it;
    ASSERT_FALSE(c.inside) << "iteration " << it;
    closest = std::min(closest, r.minDistance);
  }
  // The test has teeth: the curves were pressed into contact (whether a step had to be cut
  // depends on step sizes; AStepThatWouldJumpAcrossACurveIsCutShort makes sure of that part).
  EXPECT_GT(accepted, 900);
  EXPECT_LT(closest, 2 * p.dMin());
  EXPECT_GT(closest, p.dMin());
  EXPECT_GE(solver.minCurveDistance(), p.dMin());
  RecordProperty("closest_approach", std::to_string(closest));
  RecordProperty("intersection_cuts", solver.intersectionCuts());
}

namespace {

struct JoinResult {
  double gapOverLength, angleError;
};

JoinResult measureJoin(const NetworkSolver& solver) {
  const Network& net = solver.network();
  const Connection& cn = net.connections()[0];
  const auto a = solver.curvePositions(cn.curveA), b = solver.curvePositions(cn.curveB);
  const RestShape &ra = net.curve(cn.curveA).rest, &rb = net.curve(cn.curveB).rest;
  const double gap = (pointAt(a, ra, cn.tA) - pointAt(b, rb, cn.tB)).norm();
  const CurveLocation la = locateOnCurve(ra, cn.tA), lb = locateOnCurve(rb, cn.tB);
  const double angle = energy::angleBetween(a[ra.edgeEnd(la.edge)] - a[ra.edgeStart(la.edge)],
                                            b[rb.edgeEnd(lb.edge)] - b[rb.edgeStart(lb.edge)]);
  return {gap / (net.curve(cn.curveA).scale * ra.length), std::abs(angle - *cn.angle)};
}

}  // namespace

TEST(SolverIntersections, AStepThatWouldJumpAcrossACurveIsCutShort) {
  // A small circle pulled hard toward a target on the far side of a locked wall: the first
  // Newton step alone would carry it across (the wall is thinner than the step).
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  Network net(plane.faceCount());
  std::vector<Eigen::Vector2d> wall;
  for (int i = 0; i < 12; ++i) wall.emplace_back(i / 11.0 - 0.5, 0.0);
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), 0.0, 0.0), Vector3d(0, 1, 0), wall, false, 1.2));
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), -0.12, 0.0), Vector3d(1, 0, 0),
                                 regularPolygon(10), true, 0.05));
  net.setLocked(0, true);
  std::vector<Pull> pulls;
  const auto start = NetworkSolver(plane, net, {}).curvePositions(1);
  for (int v = 0; v < 10; ++v) pulls.push_back({1, net.curve(1).rest.arcLength[v], start[v] + Vector3d(0.27, 0, 0)});
  net.setPulls(pulls);
  SolverSettings s;
  s.maxVertexStep = 100;  // no step cap: only the crossing check stands in the way
  NetworkSolver solver(plane, net, {1}, s);
  const StepReport r = solver.step();
  ASSERT_EQ(r.status, StepReport::Status::Accepted) << r.reason;
  EXPECT_TRUE(r.intersectionCut);
  EXPECT_LT(r.stepLength, 1.0);
  for (int it = 0; it < 100; ++it) {
    solver.step();
    const CrossingCheck c = checkCurves(solver.curvePositions(0), solver.curvePositions(1), net.parameters().dMin());
    ASSERT_FALSE(c.crossed);
    ASSERT_FALSE(c.tooClose);
    for (const Vector3d& x : solver.curvePositions(1)) ASSERT_LT(x.x(), 0.0);  // still on its side
  }
  EXPECT_LT(solver.minCurveDistance(), 2 * net.parameters().dMin());  // pressed against the wall
}

TEST(SolverIntersections, BroadPhaseFindsExactlyTheOverlappingBoxesOfDifferentCurves) {
  // Random edges of varied size (a few huge, as after a long step) against brute force.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1, 1), len(0.001, 0.08);
  EdgeSet edges;
  std::vector<Vector3d> x0, x1;
  const int curves = 12;
  edges.moving.assign(curves, 1);
  edges.moving[3] = edges.moving[7] = 0;
  for (int e = 0; e < 600; ++e) {
    const Vector3d a(u(rng), u(rng), u(rng));
    const double l = e % 97 == 0 ? 1.0 : len(rng);
    const Vector3d b = a + l * Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Vector3d shift = 0.02 * Vector3d(u(rng), u(rng), u(rng));
    x0.push_back(a), x0.push_back(b), x1.push_back(a + shift), x1.push_back(b + shift);
    edges.vertices.push_back({2 * e, 2 * e + 1});
    edges.curve.push_back(e % curves);
  }
  std::vector<double> extra(600);
  for (auto& m : extra) m = 0.01 * (u(rng) + 1);
  PairExemptions ex;
  ex.add(0, 1);
  ex.add(5, 17);
  ex.finish();
  const double margin = 0.03;
  const auto found = findEdgePairs(edges, x0, x1, margin, extra, ex);
  std::vector<EdgePair> expected;
  for (int a = 0; a < 600; ++a)
    for (int b = a + 1; b < 600; ++b) {
      if (edges.curve[a] == edges.curve[b] || ex.contains(a, b)) continue;
      if (!edges.moving[edges.curve[a]] && !edges.moving[edges.curve[b]]) continue;
      auto box = [&](int e, Vector3d& lo, Vector3d& hi) {
        const double m = margin + extra[e];
        lo = x0[2 * e].cwiseMin(x0[2 * e + 1]).cwiseMin(x1[2 * e]).cwiseMin(x1[2 * e + 1]).array() - m;
        hi = x0[2 * e].cwiseMax(x0[2 * e + 1]).cwiseMax(x1[2 * e]).cwiseMax(x1[2 * e + 1]).array() + m;
      };
      Vector3d la, ha, lb, hb;
      box(a, la, ha);
      box(b, lb, hb);
      if ((la.array() <= hb.array()).all() && (lb.array() <= ha.array()).all()) expected.push_back({a, b});
    }
  EXPECT_GT(expected.size(), 100u);
  EXPECT_EQ(found, expected);
}

TEST(SolverIntersections, TimeOfImpactStopsShortOfTheThreshold) {
  // Two crossing segments approaching head-on: they reach distance 0.1 at exactly tau = 0.45.
  const Vector3d p0(-1, 0, 0), p1(1, 0, 0), q0(0, -1, 1), q1(0, 1, 1);
  const Vector3d down(0, 0, -2);  // q moves from z = 1 to z = -1
  const double toi = timeOfImpact(p0, p1, q0, q1, p0, p1, q0 + down, q1 + down, 0.1);
  EXPECT_LE(toi, 0.45);
  EXPECT_GT(toi, 0.45 - 1e-3);
  EXPECT_EQ(timeOfImpact(p0, p1, q0, q1, p0, p1, q0 + Vector3d(0, 0, 1), q1 + Vector3d(0, 0, 1), 0.1), 1.0);
}

TEST(SolverContact, ASpringJoinsTwoCurvesAtTheRequestedAngle) {
  // A branch: the start of curve B is joined to the middle of curve A at 60 degrees.
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  Network net(plane.faceCount());
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 15; ++i) line.emplace_back(i / 14.0 - 0.5, 0.0);
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), -0.25, 0.0), Vector3d(0, 1, 0), line, false, 0.6));
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), 0.25, 0.05), Vector3d(1, 1, 0), line, false, 0.6));
  Connection c;
  c.curveA = 0;
  c.tA = 0.52 * net.curve(0).rest.length;
  c.curveB = 1;
  c.tB = 0.0;
  c.angle = M_PI / 3;
  net.addConnection(c);
  NetworkSolver solver(plane, net, {0, 1});
  EXPECT_GT(measureJoin(solver).gapOverLength, 0.2);
  const auto reports = solver.run(500);
  ASSERT_EQ(reports.back().status, StepReport::Status::Converged) << reports.back().reason;
  const JoinResult j = measureJoin(solver);
  EXPECT_LT(j.gapOverLength, 1e-4);
  EXPECT_LT(j.angleError, M_PI / 180);
  RecordProperty("gap_over_length", sci(j.gapOverLength));
  RecordProperty("angle_error_degrees", sci(j.angleError * 180 / M_PI));

  // Now let the joint slide along A and drag B's far end along A: the joint moves and holds.
  Network joined = solver.network();
  Connection sliding = joined.connections()[0];
  sliding.slideA = true;
  joined.setConnection(0, sliding);
  const Vector3d along = (solver.curvePositions(0).back() - solver.curvePositions(0).front()).normalized();
  joined.addPin({0, 0, joined.curve(0).points.front()});  // A held at its ends
  joined.addPin({0, 14, joined.curve(0).points.back()});
  joined.setPulls({{1, joined.curve(1).rest.length, solver.curvePositions(1).back() + 0.2 * along}});
  NetworkSolver slider(plane, joined, {0, 1});
  const auto slid = slider.run(500);
  ASSERT_EQ(slid.back().status, StepReport::Status::Converged) << slid.back().reason;
  const JoinResult js = measureJoin(slider);
  EXPECT_LT(js.gapOverLength, 1e-4);
  EXPECT_LT(js.angleError, M_PI / 180);
  const double moved = slider.network().connections()[0].tA - sliding.tA;
  EXPECT_GT(moved, joined.curve(0).rest.edgeLengths[0]);  // it slid the pull's way, by over an edge
  RecordProperty("slid_by", sci(moved));
  RecordProperty("sliding_gap_over_length", sci(js.gapOverLength));
  RecordProperty("sliding_angle_error_degrees", sci(js.angleError * 180 / M_PI));
}

TEST(SolverTargets, AScaleTargetIsReached) {
  const ControlMesh mesh = makeIcosphere(2);
  const ProjectedSphereSurface sphere(mesh, 1.0);
  Network net(sphere.faceCount());
  EmbeddedCurve c = makeEmbeddedCurve(sphere, cw::test::sphereChartPoint(mesh, Vector3d(0, 0, 1)), Vector3d(1, 0, 0),
                                      regularPolygon(24), true, 0.1);
  c.targetScale = 0.25;
  net.addCurve(c);
  NetworkSolver solver(sphere, net, {0});
  const auto reports = solver.run(300);
  ASSERT_EQ(reports.back().status, StepReport::Status::Converged) << reports.back().reason;
  const double s = solver.network().curve(0).scale;
  // Bending is scale invariant on a plane, but on the sphere a bigger circle encloses more
  // Gaussian curvature: it settles a little short of the target. The target still dominates.
  EXPECT_NEAR(s, 0.25, 0.01);
  // And the curve really is that size: its edges have the scaled rest length.
  const auto x = solver.curvePositions(0);
  double perimeter = 0;
  for (std::size_t i = 0; i < x.size(); ++i) perimeter += (x[(i + 1) % x.size()] - x[i]).norm();
  EXPECT_NEAR(perimeter / (s * c.rest.length), 1.0, 1e-3);

  // On a plane nothing opposes the target: it is met exactly.
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  Network flat(plane.faceCount());
  EmbeddedCurve f = makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), 0.0, 0.0), Vector3d(1, 0, 0),
                                      regularPolygon(24), true, 0.1);
  f.targetScale = 0.3;
  flat.addCurve(f);
  NetworkSolver flatSolver(plane, flat, {0});
  ASSERT_EQ(flatSolver.run(300).back().status, StepReport::Status::Converged);
  EXPECT_NEAR(flatSolver.network().curve(0).scale, 0.3, 1e-9);
}

TEST(SolverActiveSet, OnlyActiveUnlockedCurvesMove) {
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  Network net(plane.faceCount());
  for (double x : {-0.5, 0.0, 0.5}) {
    EmbeddedCurve c = makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), x, 0.0), Vector3d(1, 0, 0),
                                        regularPolygon(12), true, 0.1);
    c.targetScale = 0.15;
    net.addCurve(c);
  }
  net.setLocked(2, true);
  NetworkSolver solver(plane, net, {1, 2});  // curve 0 inactive, curve 2 locked
  EXPECT_EQ(solver.dofCount(), 2 * 12 + 1);
  solver.run(50);
  EXPECT_EQ(solver.network().curve(0), net.curve(0));
  EXPECT_EQ(solver.network().curve(2), net.curve(2));
  EXPECT_NEAR(solver.network().curve(1).scale, 0.15, 1e-9);
  EXPECT_THROW(NetworkSolver(plane, net, {3}), InputError);
}

TEST(SolverRun, StopsWhenTheCallerCancels) {
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  Network net(plane.faceCount());
  EmbeddedCurve c = makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), 0.0, 0.0), Vector3d(1, 0, 0),
                                      regularPolygon(12), true, 0.05);
  jiggle(c, plane, 0.02, 5);
  c.targetScale = 0.4;
  net.addCurve(c);
  NetworkSolver solver(plane, net, {0}), reference(plane, net, {0});
  int calls = 0;
  const auto reports = solver.run(1000, [&](const StepReport&) { return ++calls < 3; });
  EXPECT_EQ(reports.size(), 3u);
  EXPECT_EQ(calls, 3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(reference.step().status, StepReport::Status::Accepted);
  EXPECT_EQ(solver.network(), reference.network());  // exactly three steps were taken
  EXPECT_NE(reference.step().status, StepReport::Status::Converged);  // and it was not done
}

TEST(SolverRun, AFailedStepLeavesTheStateUntouched) {
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  Network net(plane.faceCount());
  // A curve squeezed to a tenth of its rest size: compressed edges make the Hessian indefinite.
  EmbeddedCurve c = makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), 0.0, 0.0), Vector3d(1, 0, 0),
                                      regularPolygon(12), true, 0.03);
  c.scale = 0.3;
  net.addCurve(c);
  SolverSettings s;
  s.minRegularizationExponent = s.maxRegularizationExponent = -30;  // no usable regulariser
  NetworkSolver solver(plane, net, {0}, s);
  const StepReport r = solver.step();
  EXPECT_EQ(r.status, StepReport::Status::Rejected);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_EQ(solver.network(), net);
  EXPECT_TRUE(std::isfinite(solver.energy().total()));
  // With the regulariser allowed, the same state is solved.
  NetworkSolver ok(plane, net, {0});
  const StepReport r2 = ok.step();
  EXPECT_EQ(r2.status, StepReport::Status::Accepted) << r2.reason;
  EXPECT_TRUE(r2.regularization.has_value());
}

TEST(SolverRun, RefusesAStartWithCurvesCloserThanDMin) {
  const PlanarMeshSurface plane(makeDiskPatch(8, 0.0));
  Network net(plane.faceCount());
  const auto circle = regularPolygon(12);
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), 0.0, 0.0), Vector3d(1, 0, 0), circle, true, 0.2));
  net.addCurve(makeEmbeddedCurve(plane, cw::test::planarPoint(plane.mesh(), 0.1, 0.0), Vector3d(1, 0, 0), circle, true, 0.2));
  EXPECT_THROW(NetworkSolver(plane, net, {0, 1}), InputError);
}

TEST(SolverContact, AConnectionBetweenFarApartCurvesClosesWithoutTearingThem) {
  // A network saved from the GUI just after two circles on the icosphere were connected at
  // points far apart (the gap is several circle radii). With the exact spring Hessian, Newton
  // dragged the two connection points out into spikes and stalled there (regulariser 10^19,
  // steps of 1e-6); see HessianModel. The circles must instead glide together and join.
  const Project project = loadProject(cw::test::dataFile("solver/stuck_connection.cwk"));
  const LimitSurface limit(project.mesh);
  const LimitSurfaceEmbedding surface(limit);
  const Network& start = project.network;
  ASSERT_EQ(start.connections().size(), 1u);
  const Connection cn = start.connections()[0];
  auto gapOverLength = [&](const NetworkSolver& s) {
    const RestShape &ra = s.network().curve(cn.curveA).rest, &rb = s.network().curve(cn.curveB).rest;
    const double gap = (pointAt(s.curvePositions(cn.curveA), ra, cn.tA) - pointAt(s.curvePositions(cn.curveB), rb, cn.tB)).norm();
    return gap / (s.network().curve(cn.curveA).scale * ra.length);
  };
  std::vector<int> all(start.curveCount());
  for (int c = 0; c < start.curveCount(); ++c) all[c] = c;
  NetworkSolver solver(surface, start, all);
  EXPECT_GT(gapOverLength(solver), 0.5);
  int rejected = 0;
  solver.run(1000, [&](const StepReport& r) {
    rejected += r.status == StepReport::Status::Rejected;
    return true;
  });
  EXPECT_EQ(rejected, 0);
  EXPECT_LT(gapOverLength(solver), 1e-4);
  EXPECT_GT(solver.minCurveDistance(), start.parameters().dMin());
  // Joined, not torn: every edge within 5% of its scaled rest length, energy back near rest.
  double worstStrain = 0;
  for (int c = 0; c < start.curveCount(); ++c) {
    const auto x = solver.curvePositions(c);
    const RestShape& rest = solver.network().curve(c).rest;
    for (int e = 0; e < rest.edgeCount(); ++e) {
      const double length = (x[rest.edgeEnd(e)] - x[rest.edgeStart(e)]).norm();
      ASSERT_TRUE(std::isfinite(length));
      worstStrain = std::max(worstStrain, std::abs(length / (solver.network().curve(c).scale * rest.edgeLengths[e]) - 1));
    }
  }
  EXPECT_LT(worstStrain, 0.05);
  EXPECT_LT(solver.energy().total(), 1.0);
  RecordProperty("gap_over_length", sci(gapOverLength(solver)));
  RecordProperty("worst_edge_strain", sci(worstStrain));
  RecordProperty("energy", sci(solver.energy().total()));
}

TEST(SolverRun, TakesTheSameStepsOnAnyNumberOfThreads) {
  // Everything the helper threads take part in (assembly, factorisation, line search) is split
  // the same way on one thread: the same steps, bit for bit, on 1, 2, 3, 4 and 8 threads.
  PackSphereOptions o;
  o.curves = 21;
  const PackSphereSetup set = makePackSphere(o);
  std::vector<int> all(o.curves);
  for (int i = 0; i < o.curves; ++i) all[i] = i;
  SolverSettings one;
  one.threads = 1;
  NetworkSolver a(*set.surface, set.network, all, one);
  std::vector<StepReport> reference;
  for (int i = 0; i < 60; ++i) reference.push_back(a.step());
  for (int threads : {2, 3, 4, 8}) {
    SolverSettings many;
    many.threads = threads;
    NetworkSolver b(*set.surface, set.network, all, many);
    for (int i = 0; i < 60; ++i) {
      const StepReport& ra = reference[static_cast<std::size_t>(i)];
      const StepReport rb = b.step();
      ASSERT_EQ(ra.status, rb.status) << threads << " threads, step " << i;
      ASSERT_EQ(ra.energy, rb.energy) << threads << " threads, step " << i;
      ASSERT_EQ(ra.stepLength, rb.stepLength) << threads << " threads, step " << i;
      ASSERT_EQ(ra.factorizations, rb.factorizations) << threads << " threads, step " << i;
    }
    EXPECT_EQ(a.minCurveDistance(), b.minCurveDistance()) << threads;
    for (int c = 0; c < o.curves; ++c) EXPECT_EQ(a.curvePositions(c), b.curvePositions(c)) << threads << " threads, curve " << c;
  }
}
