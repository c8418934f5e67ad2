#include "core/analysis/modal_analysis.h"
#include "core/analysis/rod_contacts.h"
#include "core/util/input_error.h"
#include "tests/core/analysis_networks.h"

#include <gtest/gtest.h>

using namespace cw::core;
using namespace cw::test;

namespace {

/** Two circles of radius 10 in the plane z = 0 whose centre lines pass `gap` mm apart. */
RodNetworkInput touchingCircles(double gap) {
  RodNetworkInput in;
  in.rodRadius = 0.5;
  in.curves.push_back(circle({0, 0, 0}, {0, 0, 1}, 10.0, 200));
  in.curves.push_back(circle({20.0 + gap, 0, 0}, {0, 0, 1}, 10.0, 200, {-1, 0, 0}));
  return in;
}

}  // namespace

TEST(RodContacts, TouchingCurvesMeetOnceAtTheirClosestPoints) {
  const RodNetworkInput in = touchingCircles(0.6);  // rods of radius 0.5: they overlap, so fuse
  const auto contacts = findContacts(in);
  ASSERT_EQ(contacts.size(), 1u);
  const RodContact& c = contacts[0];
  EXPECT_EQ(c.a.curve, 0);
  EXPECT_EQ(c.b.curve, 1);
  EXPECT_NEAR(c.distance, 0.6, 1e-3);
  EXPECT_NEAR(c.point.x(), 10.3, 1e-2);
  // Both circles start at their point nearest the other (t = 0, or the whole length, the same).
  const double la = in.curveLength(0), lb = in.curveLength(1);
  EXPECT_NEAR(std::min(c.a.t, la - c.a.t), 0.0, 1e-6);
  EXPECT_NEAR(std::min(c.b.t, lb - c.b.t), 0.0, 1e-6);
  EXPECT_TRUE(findContacts(touchingCircles(1.2)).empty());  // 1.2 > 2 r: a visible gap
}

TEST(RodContacts, CrossingsAndParallelRuns) {
  RodNetworkInput in;
  in.rodRadius = 0.4;
  in.curves.push_back(straightLine({0, 0, 0}, {50, 0, 0}, 51));
  in.curves.push_back(straightLine({25, -10, 0.3}, {25, 10, 0.3}, 21));  // crosses curve 0 at x = 25
  in.curves.push_back(straightLine({0, 5, 0}, {38, 5, 0}, 77));
  in.curves.push_back(straightLine({0, 5.6, 0}, {40, 5.6, 0}, 41));      // runs alongside curve 2
  const auto contacts = findContacts(in);
  int crossing = 0, run = 0;
  for (const RodContact& c : contacts) {
    if (c.a.curve == 0 && c.b.curve == 1) {
      ++crossing;
      EXPECT_NEAR(c.a.t, 25.0, 1e-9);
      EXPECT_NEAR(c.distance, 0.3, 1e-9);
    }
    if (c.a.curve == 2 && c.b.curve == 3) ++run;
    if (c.a.curve == 1 && c.b.curve == 2) {
      EXPECT_NEAR(c.a.t, 15.0, 1e-9);  // curve 1 crosses curve 2 too
    }
  }
  EXPECT_EQ(crossing, 1);
  // 38 mm side by side, one contact per 10 rod radii (4 mm): windows from 0, 4, ..., 36.
  EXPECT_EQ(run, 10);
  // An explicit junction at the crossing replaces that contact.
  in.junctions.push_back({{{0, 25.0}, {1, 10.0}}});
  for (const RodContact& c : findContacts(in)) EXPECT_FALSE(c.a.curve == 0 && c.b.curve == 1);
}

TEST(RodContacts, OneCurveTouchingItself) {
  RodNetworkInput in;
  in.rodRadius = 0.5;
  in.curves.push_back(helix(5.0, 0.8, 3.0, 600));  // turns 0.8 mm apart: they fuse
  const auto contacts = findContacts(in);
  ASSERT_FALSE(contacts.empty());
  for (const RodContact& c : contacts) {
    EXPECT_EQ(c.a.curve, 0);
    EXPECT_EQ(c.b.curve, 0);
    EXPECT_NEAR(std::abs(c.b.t - c.a.t), in.curveLength(0) / 3.0, 0.05 * in.curveLength(0) / 3.0);  // one turn on
  }
}

TEST(RodContacts, FusingJoinsPiecesAndConvertingContactsGivesTheSameModel) {
  const RodNetworkInput in = touchingCircles(0.6);
  RodModelOptions loose;
  loose.segmentLength = 1.0;
  loose.fuseContacts = false;
  const RodModel apart = RodModel::build(in, loose);
  EXPECT_EQ(apart.components().size(), 2u);  // reported, and only one of them modelled
  EXPECT_EQ(apart.curves().size(), 1u);

  RodModelOptions fused = loose;
  fused.fuseContacts = true;
  const RodModel joined = RodModel::build(in, fused);
  ASSERT_EQ(joined.components().size(), 1u);
  EXPECT_EQ(joined.curves().size(), 2u);
  EXPECT_EQ(joined.bodies().size(), 1u);
  EXPECT_EQ(joined.junctions().size(), 1u);
  EXPECT_EQ(joined.explicitJunctionCount(), 0);

  RodNetworkInput converted = in;
  converted.junctions = contactsToJunctions(findContacts(in));
  const RodModel explicitModel = RodModel::build(converted, loose);
  const auto a = computeModes(joined), b = computeModes(explicitModel);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->rigidModesExcluded, 6);
  for (int i = 0; i < a->eigenvalues.size(); ++i) EXPECT_NEAR(a->eigenvalues[i], b->eigenvalues[i], 1e-9 * a->eigenvalues[i]);
}

TEST(RodModel, DownSamplingKeepsJunctionSitesAsNodes) {
  RodNetworkInput in;
  in.rodRadius = 0.25;
  in.curves.push_back(circle({0, 0, 0}, {0, 0, 1}, 10.0, 400));
  in.curves.push_back(straightLine({-15, 0.0, 0}, {15, 0.0, 0}, 301));
  const double l0 = in.curveLength(0);
  in.junctions.push_back({{{0, 0.0}, {1, 25.0}}});
  in.junctions.push_back({{{0, 0.5 * l0}, {1, 5.0}}});
  in.junctions.push_back({{{1, 13.7}}});  // an anchor between input points
  const RodModel m = RodModel::build(in, RodModelOptions{.segmentLength = 2.0, .fuseContacts = false});
  ASSERT_EQ(m.bodies().size(), 3u);
  for (const RodBody& b : m.bodies())
    for (int n : b.nodes) {
      const RodNode& node = m.nodes()[n];
      bool found = false;
      for (const RodSite& s : m.junctions()[b.junctions.front()].members)
        found = found || (s.curve == node.site.curve && std::abs(s.t - node.site.t) < 1e-9);
      EXPECT_TRUE(found);
      EXPECT_TRUE(node.rest.isApprox(in.pointAt(node.site.curve, node.site.t)));
    }
  // About 2 mm edges everywhere, and down-sampled: far fewer nodes than input points.
  for (const RodEdge& e : m.edges()) {
    EXPECT_LT(e.restLength, 2.0 * 1.5);
    EXPECT_GT(e.restLength, 2.0 * 0.5);
  }
  EXPECT_LT(m.nodes().size(), 60u);
  EXPECT_EQ(m.curves()[0].edges.size(), m.curves()[0].nodes.size());      // closed
  EXPECT_EQ(m.curves()[1].edges.size() + 1, m.curves()[1].nodes.size());  // open
}

TEST(RodModel, SitesOnOneNodeMergeIntoOneBody) {
  RodNetworkInput in;
  in.rodRadius = 0.25;
  in.curves.push_back(straightLine({0, 0, 0}, {20, 0, 0}, 21));
  in.curves.push_back(straightLine({10, -10, 0}, {10, 10, 0}, 21));
  in.curves.push_back(straightLine({10.2, -10, 1}, {10.2, 10, 1}, 21));
  in.junctions.push_back({{{0, 10.0}, {1, 10.0}}});
  in.junctions.push_back({{{0, 10.2}, {2, 10.0}}});  // 0.2 mm further on curve 0: the same node
  const RodModel m = RodModel::build(in, RodModelOptions{.segmentLength = 2.0, .fuseContacts = false});
  ASSERT_EQ(m.bodies().size(), 1u);
  EXPECT_EQ(m.bodies()[0].nodes.size(), 3u);
  EXPECT_EQ(m.bodies()[0].junctions.size(), 2u);
}
