#include "core/analysis/probe.h"
#include "core/analysis/stability_analysis.h"
#include "core/util/input_error.h"
#include "tests/core/analysis_networks.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_set>

using namespace cw::core;
using namespace cw::test;

namespace {

struct Probed {
  std::shared_ptr<const RodModel> model;
  std::vector<VirtualEdge> edges;
};

Probed prepare(const RodNetworkInput& in, double radius) {
  StabilityOptions o;
  o.model.segmentLength = 2.0;
  o.virtualEdges.radius = 20.0;
  auto r = analyzeStability(in, o, sphereDistances({0, 0, 0}, radius));
  return {r->model, r->virtualEdges};
}

}  // namespace

TEST(Probe, LocationsSpreadOverTheFreeUnsupportedNodes) {
  const Hemispheres h = twoHemispheres();
  const RodModel m = RodModel::build(h.input, RodModelOptions{.segmentLength = 2.0});
  const std::vector<int> supports = defaultSupports(m);
  const std::vector<int> loc = probeLocations(m, supports, 30, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(loc.size(), 30u);
  const std::unordered_set<int> held(supports.begin(), supports.end());
  double closest = 1e300;
  for (std::size_t i = 0; i < loc.size(); ++i) {
    EXPECT_LT(m.nodes()[loc[i]].body, 0);
    EXPECT_FALSE(held.count(loc[i]));
    for (std::size_t j = 0; j < i; ++j) closest = std::min(closest, (m.nodes()[loc[i]].rest - m.nodes()[loc[j]].rest).norm());
  }
  // 30 points spread over a sphere of radius 40 (area 20100 mm^2): about 26 mm apart if even.
  EXPECT_GT(closest, 12.0);
  EXPECT_NEAR(m.nodes()[loc[0]].rest.z(), 40.0 * std::sin(80.0 * M_PI / 180.0), 1.0);  // the top first
}

TEST(Probe, SmallLoadsRespondLinearlyAndPressInwards) {
  const Hemispheres h = twoHemispheres();
  RodNetworkInput in = h.input;  // the stiffened design, so 1e-4 N stays in the linear range
  in.junctions.push_back({{{h.upper[0], parallelArc(in, h.upper[0], 180.0)}, {h.lower[0], parallelArc(in, h.lower[0], 180.0)}}});
  const Probed p = prepare(in, h.radius);
  ProbeOptions o;
  o.loadCount = 3;
  o.force = 1e-4;
  const auto a = probeNetwork(*p.model, p.edges, o);
  o.force = 2e-4;
  const auto b = probeNetwork(*p.model, p.edges, o);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->samples.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const ProbeSample& s = a->samples[i];
    EXPECT_TRUE(s.converged);
    EXPECT_NEAR(s.force.norm(), 1e-4, 1e-16);
    EXPECT_NEAR(s.force.normalized().dot(p.model->nodes()[s.node].rest.normalized()), -1.0, 1e-9);
    EXPECT_GT(s.peak, 0.0);
    EXPECT_NEAR(b->samples[i].peak, 2.0 * s.peak, 0.01 * s.peak);
  }
  EXPECT_EQ(a->unconverged, 0);
  EXPECT_FALSE(a->supports.empty());
}

TEST(Probe, TheSuggestedConnectionReducesRelativeDisplacements) {
  const Hemispheres h = twoHemispheres();
  const Probed before = prepare(h.input, h.radius);
  StabilityOptions so;
  so.model.segmentLength = 2.0;
  so.virtualEdges.radius = 20.0;
  const auto report = analyzeStability(h.input, so, sphereDistances({0, 0, 0}, h.radius));
  RodNetworkInput fixedInput = h.input;
  fixedInput.junctions.push_back({{report->weakSpots[0].a, report->weakSpots[0].b}});
  const Probed after = prepare(fixedInput, h.radius);
  ProbeOptions o;
  o.loadCount = 4;
  o.force = 0.002;  // N: the single joint of the weak design bends visibly, but does not fold
  const auto a = probeNetwork(*before.model, before.edges, o);
  const auto b = probeNetwork(*after.model, after.edges, o);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->unconverged, 0);
  EXPECT_EQ(b->unconverged, 0);
  EXPECT_GT(a->averagePeak, 5.0 * b->averagePeak);
  EXPECT_GT(a->peak, 5.0 * b->peak);
}

TEST(Probe, PeaksAreThoseOfTightlyConvergedEquilibria) {
  // Whatever path the iterations take (quasi-Newton, Gauss-Newton and exact tangents), the
  // report is that of the equilibria: solved again to a residual 1e5 times smaller, each load
  // case's peak agrees within the solver tolerance.
  const Hemispheres h = twoHemispheres();
  const Probed p = prepare(h.input, h.radius);
  for (double force : {1e-4, 0.002}) {  // linear, and bending visibly
    SCOPED_TRACE(force);
    ProbeOptions o;
    o.loadCount = 6;
    o.force = force;
    const auto r = probeNetwork(*p.model, p.edges, o);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->unconverged, 0);
    const StaticSolver solver(*p.model, r->supports);
    for (const ProbeSample& s : r->samples) {
      const std::vector<NodalLoad> loads{{s.node, s.force, Eigen::Vector3d::Zero()}};
      const auto tight = solver.solve(loads, StaticOptions{.maxIterations = 200, .tolerance = 1e-11});
      ASSERT_TRUE(tight && tight->converged);
      double peak = 0.0;
      for (const VirtualEdge& e : p.edges) peak = std::max(peak, std::abs(edgeStrain(e, tight->state)));
      EXPECT_NEAR(s.peak, peak, 1e-4 * peak);
    }
  }
}

TEST(Probe, CancellingStopsProbing) {
  const Hemispheres h = twoHemispheres();
  const Probed p = prepare(h.input, h.radius);
  ProbeOptions o;
  o.loadCount = 50;
  o.force = 0.002;
  o.threads = 1;  // progress advances by the Newton iterations of one load case at a time
  int calls = 0;
  double last = 0.0;
  const auto r = probeNetwork(*p.model, p.edges, o, [&](double f) {
    ++calls;
    last = f;
    return f < 0.03;
  });
  EXPECT_FALSE(r.has_value());
  EXPECT_LE(last, 0.04 + 1e-12);  // no later than the start of the third of 50 load cases
  EXPECT_LT(calls, 40);
  EXPECT_THROW(probeNetwork(*p.model, p.edges, ProbeOptions{.loadCount = 0}), InputError);
  EXPECT_THROW(probeNetwork(*p.model, p.edges, ProbeOptions{.force = -1.0}), InputError);
}

TEST(Probe, ThreadsGiveTheSingleThreadedResult) {
  const Hemispheres h = twoHemispheres();
  const Probed p = prepare(h.input, h.radius);
  ProbeOptions o;
  o.loadCount = 4;
  o.force = 0.002;  // the weak design bends visibly: exact tangents, chord steps, line searches
  o.threads = 1;
  const auto one = probeNetwork(*p.model, p.edges, o);
  ASSERT_TRUE(one);
  ASSERT_EQ(one->samples.size(), 4u);
  int iterations = 0;
  for (const ProbeSample& s : one->samples) iterations += s.iterations;
  EXPECT_GT(iterations, 4 * 8);
  for (int threads : {2, 64}) {  // 64: more threads than load cases
    SCOPED_TRACE(threads);
    o.threads = threads;
    const auto many = probeNetwork(*p.model, p.edges, o);
    ASSERT_TRUE(many);
    ASSERT_EQ(many->samples.size(), one->samples.size());
    for (std::size_t i = 0; i < one->samples.size(); ++i) {
      const ProbeSample &a = one->samples[i], &b = many->samples[i];
      EXPECT_EQ(a.node, b.node);
      EXPECT_EQ(a.force, b.force);
      EXPECT_EQ(a.peak, b.peak);  // bit for bit
      EXPECT_EQ(a.peakEdge, b.peakEdge);
      EXPECT_EQ(a.converged, b.converged);
      EXPECT_EQ(a.iterations, b.iterations);
    }
    EXPECT_EQ(many->averagePeak, one->averagePeak);
    EXPECT_EQ(many->peak, one->peak);
    EXPECT_EQ(many->peakSample, one->peakSample);
    EXPECT_EQ(many->unconverged, one->unconverged);
    EXPECT_EQ(many->supports, one->supports);
  }
}

TEST(Probe, ProgressRisesOnTheCallingThread) {
  const Hemispheres h = twoHemispheres();
  const Probed p = prepare(h.input, h.radius);
  ProbeOptions o;
  o.loadCount = 6;
  o.force = 0.0005;
  o.threads = 3;
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<double> seen;
  bool elsewhere = false;
  const auto r = probeNetwork(*p.model, p.edges, o, [&](double f) {
    elsewhere |= std::this_thread::get_id() != caller;
    seen.push_back(f);
    return true;
  });
  ASSERT_TRUE(r);
  EXPECT_FALSE(elsewhere);
  ASSERT_GT(seen.size(), 6u);
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_LE(seen[i - 1], seen[i]);
}

namespace {

/** CPU time of the whole process (all threads), in seconds. */
double processSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

TEST(Probe, CancellingStopsEveryThread) {
  const Hemispheres h = twoHemispheres();
  const Probed p = prepare(h.input, h.radius);
  // Enough loads that the whole run is long against what starting the threads and each one's
  // first tangent cost (the cancelled runs below pay those too).
  ProbeOptions o;
  o.loadCount = 150;
  o.force = 0.0005;
  o.threads = 1;
  double t0 = processSeconds();
  ASSERT_TRUE(probeNetwork(*p.model, p.edges, o));
  const double full = processSeconds() - t0;

  // Cancelled by the progress callback, on the calling thread.
  o.threads = 3;
  t0 = processSeconds();
  double last = 0.0;
  const auto a = probeNetwork(*p.model, p.edges, o, [&](double f) {
    last = f;
    return f < 0.1;
  });
  EXPECT_FALSE(a.has_value());
  EXPECT_GE(last, 0.1);
  EXPECT_LT(last, 0.5);
  // Every thread stops at its next Newton iteration: far less work than the whole run.
  EXPECT_LT(processSeconds() - t0, 0.6 * full);

  // Cancelled from another thread, as a GUI's cancel button does: the callback only reads a flag.
  std::atomic<bool> cancel{false}, started{false};
  std::thread canceller([&] {
    while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    cancel = true;
  });
  t0 = processSeconds();
  const auto b = probeNetwork(*p.model, p.edges, o, [&](double f) {
    if (f >= 0.1) started = true;
    return !cancel;
  });
  canceller.join();
  EXPECT_FALSE(b.has_value());
  EXPECT_LT(processSeconds() - t0, 0.6 * full);

  // An exception from the callback stops the other threads too, and reaches the caller.
  EXPECT_THROW(probeNetwork(*p.model, p.edges, o, [](double f) -> bool {
    if (f >= 0.1) throw std::runtime_error("stop");
    return true;
  }), std::runtime_error);
}

TEST(Probe, ThreadCountMustBePositive) {
  const Hemispheres h = twoHemispheres();
  const Probed p = prepare(h.input, h.radius);
  const ProbeOptions defaults;  // named, not a temporary: GCC 12 misreads a temporary's vector as uninitialised
  EXPECT_GE(defaults.threads, 1);
  EXPECT_EQ(defaults.threads, hardwareThreadCount());
  for (int threads : {0, -2}) {
    try {
      ProbeOptions options;
      options.loadCount = 2;
      options.threads = threads;
      probeNetwork(*p.model, p.edges, options);
      ADD_FAILURE() << "no InputError for " << threads << " threads";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("thread"), std::string::npos) << e.what();
    }
  }
}
