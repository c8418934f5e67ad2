#include "core/analysis/probe.h"
#include "core/analysis/stability_analysis.h"
#include "core/util/input_error.h"
#include "tests/core/analysis_networks.h"

#include <gtest/gtest.h>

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

TEST(Probe, CancellingStopsProbing) {
  const Hemispheres h = twoHemispheres();
  const Probed p = prepare(h.input, h.radius);
  ProbeOptions o;
  o.loadCount = 50;
  o.force = 0.002;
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
