// The Loop limit surface evaluator against independent references: OpenMesh's Loop
// subdivision, Loop's closed-form vertex limit masks, and finite differences of itself.
#include "core/mesh/mesh_validation.h"
#include "core/util/input_error.h"
#include "tests/core/surface_test_support.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <thread>

using namespace cw::core;
using namespace cw::test;

namespace {

double maxError(const LimitSurface& s, const TrackedRefinement& r) {
  double err = 0;
  for (int v = 0; v < r.mesh.vertexCount(); ++v)
    err = std::max(err, (s.position(r.params[v]) - r.mesh.vertices.row(v).transpose()).norm());
  return err / s.scale();
}

}  // namespace

// Refined control points converge to the limit surface at their parameters: the error must
// shrink every level and end well below 1e-3 of the bounding-box diagonal. Where the mesh is
// regular it shrinks by 4 per level; next to an irregular vertex of valence n only by
// 1 / lambda_n, lambda_n = 3/8 + cos(2 pi / n) / 4 the subdominant eigenvalue of Loop's
// subdivision matrix (1.73 at valence 10, never below 1.6).
TEST(LimitSurface, ConvergesToOpenMeshLoopRefinement) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    const std::vector<TrackedRefinement> levels = refineTracked(s, 6);
    std::vector<double> errors;
    for (const auto& level : levels) errors.push_back(maxError(s, level));
    for (std::size_t l = 1; l < errors.size(); ++l) {
      SCOPED_TRACE("level " + std::to_string(l + 1));
      EXPECT_LT(errors[l], errors[l - 1] / (name == "torus" ? 3.5 : 1.6));
    }
    EXPECT_LT(errors.back(), 1e-3);
    std::printf("%-10s refined-vertex error / diagonal by level:", name.c_str());
    for (double e : errors) std::printf(" %.2e", e);
    std::printf("\n");
  }
}

// Loop's closed-form limit masks give the exact limit of every refined vertex: applied to the
// level-2 OpenMesh mesh they test the evaluator inside faces, not only at control vertices,
// and at the irregular vertices themselves (inside the end caps). Exact to rounding.
TEST(LimitSurface, MatchesClosedFormLimitOfRefinedVertices) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    const TrackedRefinement r = refineTracked(s, 2).back();
    const OneRings rings = oneRings(r.mesh);
    double posErr = 0, normalErr = 0;
    for (int v = 0; v < r.mesh.vertexCount(); ++v) {
      const SurfaceEval e = s.evaluate(r.params[v]);
      posErr = std::max(posErr, (e.x - loopLimitPosition(r.mesh, rings, v)).norm() / s.scale());
      if (!rings.boundary[v]) normalErr = std::max(normalErr, 1.0 - e.normal.dot(loopLimitNormal(r.mesh, rings, v)));
    }
    EXPECT_LT(posErr, 1e-12);
    EXPECT_LT(normalErr, 1e-12);
    std::printf("%-10s closed-form limit: position %.2e, 1 - cos(normal) %.2e\n", name.c_str(), posErr, normalErr);
  }
}

// Far from the origin the surface must be the same surface, moved: the end-cap stencils of
// OpenSubdiv are not affine unless renormalised, and single-precision local points lose ~1e-7
// of the coordinates. Points crowd the irregular vertices, where end caps live.
TEST(LimitSurface, IsTranslationInvariantFarFromTheOrigin) {
  const Eigen::Vector3d offset(1000.0, -2000.0, 500.0);
  const LimitSurface near(bunny()), far(translated(bunny(), offset));
  std::vector<SurfacePoint> points = pointsNearIrregularVertices(bunny(), 200);
  const OneRings rings = oneRings(bunny());
  for (int f = 0; f < bunny().faceCount(); f += 7) points.push_back(cornerPoint(f, 0));
  double posErr = 0, normalErr = 0, derivErr = 0;
  for (const SurfacePoint& p : points) {
    const SurfaceEval a = near.evaluate(p), b = far.evaluate(p);
    posErr = std::max(posErr, (b.x - offset - a.x).norm() / near.scale());
    normalErr = std::max(normalErr, 1.0 - a.normal.dot(b.normal));
    derivErr = std::max({derivErr, (a.xu - b.xu).norm() / a.xu.norm(), (a.xv - b.xv).norm() / a.xv.norm()});
  }
  EXPECT_LT(posErr, 1e-12);
  EXPECT_LT(normalErr, 1e-12);
  EXPECT_LT(derivErr, 1e-10);
  // And the far copy still matches Loop's limit masks at the control vertices.
  const ControlMesh farMesh = translated(bunny(), offset);
  double maskErr = 0;
  for (int f = 0; f < farMesh.faceCount(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int v = farMesh.faces(f, c);
      maskErr = std::max(maskErr, (far.position(cornerPoint(f, c)) - loopLimitPosition(farMesh, rings, v)).norm());
    }
  EXPECT_LT(maskErr / far.scale(), 1e-12);
  std::printf("translated by 1000s: position %.2e, 1 - cos(normal) %.2e, derivatives %.2e, mask %.2e\n", posErr,
              normalErr, derivErr, maskErr / far.scale());
}

namespace {

/** Central differences of the evaluator with a step well inside the point's sub-patch (the
 *  surface is polynomial only within one), compared with the analytic derivatives. Returns the
 *  largest relative errors of the first and of the second derivatives. */
std::pair<double, double> finiteDifferenceErrors(const LimitSurface& s, const SurfacePoint& p) {
  const double h = 1e-4 * std::ldexp(1.0, -s.patchInfo(p).depth);
  const SurfaceEval e = s.evaluate(p);
  const auto at = [&](double du, double dv) { return s.evaluate({p.face, p.u + du, p.v + dv}); };
  const SurfaceEval up = at(h, 0), um = at(-h, 0), vp = at(0, h), vm = at(0, -h);
  const Eigen::Vector3d fdU = (up.x - um.x) / (2 * h), fdV = (vp.x - vm.x) / (2 * h);
  const double first = std::max((fdU - e.xu).norm() / e.xu.norm(), (fdV - e.xv).norm() / e.xv.norm());
  const Eigen::Vector3d fdUU = (up.xu - um.xu) / (2 * h), fdVV = (vp.xv - vm.xv) / (2 * h);
  const Eigen::Vector3d fdUV = (vp.xu - vm.xu) / (2 * h), fdVU = (up.xv - um.xv) / (2 * h);
  // Relative to the size of the whole second-derivative set: x_uv alone may be near zero.
  const double size = std::max({e.xuu.norm(), e.xuv.norm(), e.xvv.norm()});
  const double second = std::max({(fdUU - e.xuu).norm(), (fdVV - e.xvv).norm(), (fdUV - e.xuv).norm(),
                                  (fdVU - e.xuv).norm()}) / size;
  return {first, second};
}

}  // namespace

// Derivatives against central differences of the evaluator, at random points and crowded
// around irregular vertices, in the rotated middle sub-triangles too (where OpenSubdiv gets
// the sign of the second derivatives wrong) and in end-cap patches (where Gregory end caps
// would give approximate first derivatives).
TEST(LimitSurface, DerivativesMatchCentralFiniteDifferences) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    std::vector<SurfacePoint> points = randomPoints(mesh, 300, 7);
    for (SurfacePoint& p : points) {  // keep the finite-difference stencil inside the face
      p.u = 0.01 + 0.97 * p.u;
      p.v = 0.01 + 0.97 * p.v;
    }
    const std::vector<SurfacePoint> near = pointsNearIrregularVertices(mesh, 60);
    points.insert(points.end(), near.begin(), near.end());
    int rotated = 0, endCaps = 0, deep = 0;
    double worstFirst = 0, worstSecond = 0;
    for (const SurfacePoint& p : points) {
      const PatchInfo info = s.patchInfo(p);
      rotated += info.rotated, endCaps += info.endCap, deep += info.depth >= 5;
      const auto [first, second] = finiteDifferenceErrors(s, p);
      worstFirst = std::max(worstFirst, first);
      worstSecond = std::max(worstSecond, second);
      ASSERT_LT(first, 1e-5) << "face " << p.face << " u " << p.u << " v " << p.v << " depth " << info.depth;
      ASSERT_LT(second, 1e-5) << "face " << p.face << " u " << p.u << " v " << p.v << " depth " << info.depth
                              << (info.rotated ? " rotated" : "");
    }
    if (name != "torus") {  // the torus is regular: no adaptive patches at all
      EXPECT_GT(rotated, 50);
      EXPECT_GT(endCaps, 20);
      EXPECT_GT(deep, 50);
    }
    std::printf("%-10s finite differences: first %.1e, second %.1e over %zu points (%d rotated, %d end caps)\n",
                name.c_str(), worstFirst, worstSecond, points.size(), rotated, endCaps);
  }
}

// Along a shared edge the two triangles' patches meet: same position everywhere, and the same
// tangent plane (the surface is C1) except in the end caps right at irregular vertices.
TEST(LimitSurface, IsContinuousAcrossEdges) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    const FaceAdjacency& adj = s.adjacency();
    const std::vector<int> irregular = irregularVertices(mesh);
    std::vector<bool> isIrregular(mesh.vertexCount(), false);
    for (int v : irregular) isIrregular[v] = true;
    double posErr = 0, normalErr = 0, edgeTangentErr = 0;
    int compared = 0;
    for (int f = 0; f < mesh.faceCount(); ++f)
      for (int e = 0; e < 3; ++e) {
        const int g = adj.neighbourFace[f][e];
        if (g < f) continue;  // each interior edge once
        for (double t : {0.0, 1e-3, 0.02, 0.25, 0.5, 0.77, 0.98, 1.0 - 1e-3, 1.0}) {
          double b[3] = {0, 0, 0};
          b[e] = 1 - t, b[(e + 1) % 3] = t;
          const SurfacePoint p{f, b[1], b[2]};
          const auto q = s.expressInFace(p, g);
          ASSERT_TRUE(q.has_value());
          const SurfaceEval a = s.evaluate(p), c = s.evaluate(*q);
          posErr = std::max(posErr, (a.x - c.x).norm());
          // Near an irregular end (in its end caps) the tangent planes agree only approximately.
          const bool nearIrregular = (isIrregular[mesh.faces(f, e)] && t < 0.02) ||
                                     (isIrregular[mesh.faces(f, (e + 1) % 3)] && t > 0.98);
          if (!nearIrregular) {
            normalErr = std::max(normalErr, 1.0 - a.normal.dot(c.normal));
            ++compared;
          }
          // The derivative along the edge is the same curve's derivative from both sides.
          const Eigen::Vector2d along[3] = {{1, 0}, {-1, 1}, {0, -1}};  // corner e -> e + 1
          const int ge = adj.neighbourEdge[f][e];
          const Eigen::Vector3d ta = jacobianOf(a) * along[e], tc = -(jacobianOf(c) * along[ge]);
          if (!nearIrregular) edgeTangentErr = std::max(edgeTangentErr, (ta - tc).norm() / ta.norm());
        }
      }
    EXPECT_LT(posErr, 1e-10);
    EXPECT_LT(normalErr, 1e-12);
    EXPECT_LT(edgeTangentErr, 1e-10);
    EXPECT_GT(compared, mesh.faceCount());
    std::printf("%-10s across edges: position %.1e, 1 - cos(normal) %.1e, edge tangent %.1e\n", name.c_str(),
                posErr, normalErr, edgeTangentErr);
  }
}

// The control-vertex stencils behind basisWeights are built on its first call: several threads
// asking at once on a fresh surface all get what one thread alone gets.
TEST(LimitSurface, BasisWeightsBuiltOnFirstUseAreTheSameFromManyThreads) {
  const ControlMesh mesh = makeIcosphere(1);  // valence-5 vertices: end caps
  const std::vector<SurfacePoint> points = pointsNearIrregularVertices(mesh, 8);
  const LimitSurface alone(mesh);
  std::vector<BasisWeights> expected;
  for (const SurfacePoint& p : points) expected.push_back(alone.basisWeights(p));
  const LimitSurface shared(mesh);
  constexpr int kThreads = 4;
  std::vector<std::vector<BasisWeights>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (const SurfacePoint& p : points) got[t].push_back(shared.basisWeights(p));
    });
  for (auto& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t)
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(got[t][i].vertices, expected[i].vertices);
      EXPECT_EQ(got[t][i].w, expected[i].w);
      EXPECT_EQ(got[t][i].wuu, expected[i].wuu);
    }
}

// The basis weights are the surface: applied to the control vertices they give the evaluation,
// they are affine (sum to 1, derivatives sum to 0: OpenSubdiv's raw end-cap stencils do not)
// and a per-vertex field that is a linear function of position interpolates to that function.
TEST(LimitSurface, BasisWeightsReproduceTheSurfaceAndAreAffine) {
  for (const auto& [name, mesh] : testMeshes()) {
    SCOPED_TRACE(name);
    const LimitSurface s(mesh);
    std::vector<SurfacePoint> points = randomPoints(mesh, 100, 3);
    const std::vector<SurfacePoint> near = pointsNearIrregularVertices(mesh, 30);
    points.insert(points.end(), near.begin(), near.end());
    const Eigen::Vector3d a(0.3, -1.2, 0.7);
    std::vector<double> field(mesh.vertexCount());
    for (int v = 0; v < mesh.vertexCount(); ++v) field[v] = a.dot(mesh.vertices.row(v).transpose()) + 2.5;
    for (const SurfacePoint& p : points) {
      const BasisWeights b = s.basisWeights(p);
      const SurfaceEval e = s.evaluate(p);
      ASSERT_TRUE(std::is_sorted(b.vertices.begin(), b.vertices.end()));
      ASSERT_EQ(std::adjacent_find(b.vertices.begin(), b.vertices.end()), b.vertices.end());
      Eigen::Vector3d x = Eigen::Vector3d::Zero(), xu = x, xv = x, xuu = x, xuv = x, xvv = x;
      double sw = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0;
      for (std::size_t i = 0; i < b.vertices.size(); ++i) {
        const Eigen::Vector3d c = mesh.vertices.row(b.vertices[i]).transpose();
        x += b.w[i] * c, xu += b.wu[i] * c, xv += b.wv[i] * c;
        xuu += b.wuu[i] * c, xuv += b.wuv[i] * c, xvv += b.wvv[i] * c;
        sw += b.w[i], su += b.wu[i], sv += b.wv[i], suu += b.wuu[i], suv += b.wuv[i], svv += b.wvv[i];
      }
      const double tol = 1e-11 * s.scale();
      EXPECT_LT((x - e.x).norm(), tol);
      EXPECT_LT((xu - e.xu).norm(), tol * 64);  // derivative weights grow with 2^depth
      EXPECT_LT((xv - e.xv).norm(), tol * 64);
      EXPECT_LT((xuu - e.xuu).norm(), tol * 4096);
      EXPECT_LT((xuv - e.xuv).norm(), tol * 4096);
      EXPECT_LT((xvv - e.xvv).norm(), tol * 4096);
      EXPECT_NEAR(sw, 1.0, 1e-13);
      EXPECT_NEAR(su, 0.0, 1e-11);
      EXPECT_NEAR(sv, 0.0, 1e-11);
      EXPECT_NEAR(suu, 0.0, 1e-8);
      EXPECT_NEAR(suv, 0.0, 1e-8);
      EXPECT_NEAR(svv, 0.0, 1e-8);
      const FieldEval f = s.evaluateField(field, p);
      EXPECT_NEAR(f.value, a.dot(e.x) + 2.5, 1e-11 * s.scale());
      EXPECT_NEAR(f.du, a.dot(e.xu), 1e-9 * s.scale());
      EXPECT_NEAR(f.dv, a.dot(e.xv), 1e-9 * s.scale());
    }
  }
}

TEST(LimitSurface, BatchedAndConcurrentEvaluationEqualSingleEvaluation) {
  const LimitSurface s(bunny());
  const std::vector<SurfacePoint> points = randomPoints(bunny(), 4000, 11);
  std::vector<SurfaceEval> batch(points.size());
  s.evaluate(points, batch);
  std::vector<std::vector<SurfaceEval>> perThread(4, std::vector<SurfaceEval>(points.size()));
  std::vector<std::thread> threads;
  for (auto& out : perThread) threads.emplace_back([&] { s.evaluate(points, out); });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SurfaceEval one = s.evaluate(points[i]);
    ASSERT_EQ(one.x, batch[i].x);
    ASSERT_EQ(one.xuv, batch[i].xuv);
    ASSERT_EQ(one.normal, batch[i].normal);
    ASSERT_EQ(s.position(points[i]), one.x);
    for (const auto& out : perThread) ASSERT_EQ(out[i].xvv, one.xvv);
  }
}

TEST(LimitSurface, RejectsBadPointsWithAClearError) {
  const LimitSurface s(makeIcosphere(1));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto expectError = [&](const SurfacePoint& p, const std::string& words) {
    try {
      (void)s.evaluate(p);
      ADD_FAILURE() << "no error for face " << p.face << " u " << p.u << " v " << p.v;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expectError({-1, 0.2, 0.2}, "face index out of range");
  expectError({s.faceCount(), 0.2, 0.2}, "face index out of range");
  expectError({0, -0.1, 0.2}, "outside its triangle");
  expectError({0, 0.6, 0.5}, "outside its triangle");
  expectError({0, nan, 0.2}, "non-finite");
  expectError({0, 0.2, std::numeric_limits<double>::infinity()}, "non-finite");
  EXPECT_THROW((void)s.basisWeights({0, 1.5, 0}), InputError);
  EXPECT_THROW((void)s.position({0, 0.5, 0.6}), InputError);
  EXPECT_THROW((void)s.patchInfo({99999, 0, 0}), InputError);
  std::vector<SurfacePoint> points{{0, 0.1, 0.1}, {1, 0.1, 0.1}};
  std::vector<SurfaceEval> out(1);
  EXPECT_THROW(s.evaluate(points, out), InputError);
  points[1].face = -3;
  out.resize(2);
  EXPECT_THROW(s.evaluate(points, out), InputError);
  EXPECT_THROW((void)s.evaluateField(std::vector<double>(3, 0.0), {0, 0.1, 0.1}), InputError);
  // Rounding-size overshoot is accepted and clamped, not rejected.
  EXPECT_NO_THROW((void)s.evaluate({0, 0.5 + 1e-14, 0.5}));
  EXPECT_NO_THROW((void)s.evaluate({0, -1e-14, 0.5}));
}

TEST(LimitSurface, RejectsMeshesThatAreNotTriangle2Manifolds) {
  EXPECT_THROW(LimitSurface(ControlMesh{}), InputError);
  ControlMesh nanMesh = makeIcosphere(0);
  nanMesh.vertices(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((LimitSurface(nanMesh)), InputError);
  ControlMesh badIndex = makeIcosphere(0);
  badIndex.faces(2, 1) = 500;
  EXPECT_THROW((LimitSurface(badIndex)), InputError);
  // Three triangles on one edge.
  ControlMesh fin;
  fin.vertices.resize(5, 3);
  fin.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  fin.faces.resize(3, 3);
  fin.faces << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  EXPECT_THROW((LimitSurface(fin)), InputError);
  for (const char* file : {"bad_meshes/nonmanifold_vertex.obj", "bad_meshes/inconsistent_orientation.obj"}) {
    SCOPED_TRACE(file);
    EXPECT_THROW((void)importMesh(dataFile(file)), InputError);  // such meshes never get this far
  }
  EXPECT_THROW((LimitSurface(makeIcosphere(1), {0})), InputError);
}

// The view's tessellations are built once per level, on whichever thread asks first, and shared.
TEST(LimitSurface, SharedTessellationsAreBuiltOnceAndEqualFreshOnes) {
  const LimitSurface s(makeIcosphere(1));
  EXPECT_FALSE(s.hasSharedTessellation(3));
  std::vector<std::shared_ptr<const LimitTessellation>> got(4);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < got.size(); ++k) threads.emplace_back([&, k] { got[k] = s.sharedTessellation(3); });
  for (std::thread& t : threads) t.join();
  EXPECT_TRUE(s.hasSharedTessellation(3));
  EXPECT_FALSE(s.hasSharedTessellation(2));
  for (const auto& g : got) EXPECT_EQ(g.get(), got.front().get());  // one build, shared
  const LimitTessellation fresh = s.tessellate(3);
  EXPECT_EQ(got.front()->positions, fresh.positions);
  EXPECT_EQ(got.front()->triangles, fresh.triangles);
  EXPECT_THROW((void)s.sharedTessellation(9), InputError);
  EXPECT_FALSE(s.hasSharedTessellation(-1));
}
