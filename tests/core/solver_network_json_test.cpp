#include "core/solver/curve_placement.h"
#include "core/solver/network_json.h"
#include "core/util/input_error.h"

#include <cmath>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

using namespace cw::core;
using ::testing::HasSubstr;
using nlohmann::json;

namespace {

Network sampleNetwork() {
  Network net(20);
  NetworkParameters p;
  p.rodRadius = 0.0123456789;
  p.dMax = 0.1 / 3;
  p.stiffness.bending = 2.5;
  net.setParameters(p);
  for (int c = 0; c < 3; ++c) {
    EmbeddedCurve curve;
    curve.rest = c == 1 ? makeRestShape({{0, 0}, {1, 0}, {1.5, 0.7}, {2, 0.5}}, false) : makeRestShape(regularPolygon(9), true);
    for (int i = 0; i < curve.rest.vertexCount(); ++i) curve.points.push_back({(c * 7 + i) % 20, 0.1 + 0.07 * i, 1.0 / 3});
    curve.scale = 0.1 * (c + 1) + 1e-17;
    if (c != 1) curve.targetScale = M_PI / 10;
    net.addCurve(curve);
  }
  net.addConnection({0, 0.25, 1, 1.0, M_PI / 5, true, false});
  net.addConnection({1, 0.0, 2, 2.0, std::nullopt, false, true});
  net.addPin({1, 3, {5, 0.2, 0.3}});
  net.setPulls({{2, 1.5, {0.1, -2.0, 1.0 / 7}}});
  net.setLocked(2, true);
  return net;
}

std::string errorOf(const json& j, std::optional<int> faces = std::nullopt) {
  try {
    networkFromJson(j, faces);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(NetworkJson, RoundTripsExactly) {
  const Network net = sampleNetwork();
  const json j = networkToJson(net);
  // Through text, as a project file does.
  const Network back = networkFromJson(json::parse(j.dump()), 20);
  EXPECT_TRUE(back == net);
  EXPECT_EQ(back.curve(0).scale, net.curve(0).scale);  // bit-exact
  EXPECT_EQ(back.parameters().dMax, 0.1 / 3);
  EXPECT_EQ(j["curves"][1]["target_scale"], nullptr);
  EXPECT_EQ(j["connections"][1]["angle"], nullptr);
  EXPECT_EQ(j["curves"][2]["locked"], true);
}

TEST(NetworkJson, RejectsBadInputNamingTheElement) {
  const json good = networkToJson(sampleNetwork());
  json j = good;
  j.erase("curves");
  EXPECT_THAT(errorOf(j), HasSubstr("network: missing field 'curves'"));
  j = good;
  j["curves"][1]["points"][2] = {3, 0.5};
  EXPECT_THAT(errorOf(j), HasSubstr("network.curves[1].points[2] must be [face, u, v]"));
  j = good;
  j["curves"][0]["points"][4][0] = 20;
  EXPECT_THAT(errorOf(j), HasSubstr("network.curves[0]: curve 0 vertex 4: face 20 is not a face"));
  j = good;
  j["curves"][0]["rest"]["edge_lengths"][3] = 0.0;
  EXPECT_THAT(errorOf(j), HasSubstr("network.curves[0].rest: curve edge 3 has zero"));
  j = good;
  j["curves"][0]["rest"]["curvatures"][3] = nullptr;  // how a NaN is written
  EXPECT_THAT(errorOf(j), HasSubstr("curvatures[3] must be a finite number"));
  j = good;
  j["curves"][1]["rest"]["curvatures"] = {0.0, 0.0};
  EXPECT_THAT(errorOf(j), HasSubstr("at least 3 vertices"));
  j = good;
  j["parameters"]["stiffness"]["contact"] = -1.0;
  EXPECT_THAT(errorOf(j), HasSubstr("network.parameters: stiffness mu_c"));
  j = good;
  j["connections"][0]["t_b"] = 100.0;
  EXPECT_THAT(errorOf(j), HasSubstr("network.connections[0]: connection on curve 1: curve parameter 100"));
  j = good;
  j["pins"][0]["at"][0] = -3;
  EXPECT_THAT(errorOf(j), HasSubstr("network.pins[0]"));
  j = good;
  j["pulls"][0]["target"] = {1.0, 2.0};
  EXPECT_THAT(errorOf(j), HasSubstr("network.pulls[0].target must be [x, y, z]"));
  j = good;
  j["curves"][0]["scale"] = "big";
  EXPECT_THAT(errorOf(j), HasSubstr("network.curves[0].scale must be a number"));
  EXPECT_THAT(errorOf(good, 19), HasSubstr("made for a surface with 20 faces, this one has 19"));
}
