#include "core/mesh/mesh_import.h"
#include "core/mesh/sample_meshes.h"
#include "core/project/project.h"
#include "core/util/input_error.h"
#include "tests/test_paths.h"

#include <filesystem>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace cw::core;
using ::testing::HasSubstr;

namespace {

Project bunnyProject() {
  Project p;
  p.mesh = importMesh(cw::test::sampleFile("bunny.obj")).mesh;
  p.meshSource = "bunny.obj";
  p.network = Network(p.mesh.faceCount());  // the network lives on this mesh
  p.parameters.rodRadius = 0.0375;
  p.parameters.modelSizeMm = 80.0;
  p.parameters.displaySubdivisionLevel = 2;
  return p;
}

std::string parseError(const std::string& text) {
  try {
    projectFromJson(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string loadError(const std::string& path) {
  try {
    loadProject(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Project, SaveThenLoadGivesAnIdenticalDocument) {
  const Project p = bunnyProject();
  const auto path = std::filesystem::temp_directory_path() / "curvework_rt.cwk";
  saveProject(p, path.string());
  const Project back = loadProject(path.string());
  EXPECT_TRUE(back == p);
  // Bit-exact doubles, not just close ones.
  EXPECT_EQ(back.mesh.vertices, p.mesh.vertices);
  std::filesystem::remove(path);
}

TEST(Project, JsonCarriesFormatNameAndVersion) {
  const nlohmann::json j = nlohmann::json::parse(projectToJson(bunnyProject()));
  EXPECT_EQ(j["format"], "curvework-project");
  EXPECT_EQ(j["version"], kProjectFormatVersion);
  EXPECT_EQ(j["mesh"]["vertices"].size(), 1839u);
}

TEST(Project, NewerVersionIsRefusedWithAClearMessage) {
  nlohmann::json j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["version"] = kProjectFormatVersion + 1;
  EXPECT_THAT(parseError(j.dump()), HasSubstr("newer than this Curvework reads"));
}

TEST(Project, MalformedJsonNamesThePosition) {
  EXPECT_THAT(parseError("{\"format\": \"curvework-project\", \"version\": 1,"), HasSubstr("malformed project JSON at byte"));
}

TEST(Project, WrongFormatNameIsRefused) {
  EXPECT_THAT(parseError(R"({"format": "something-else", "version": 1})"), HasSubstr("not a Curvework project"));
}

TEST(Project, MissingAndIllTypedFieldsAreNamed) {
  nlohmann::json j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["parameters"].erase("rod_radius");
  EXPECT_THAT(parseError(j.dump()), HasSubstr("missing field 'rod_radius'"));
  j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["mesh"]["faces"][7] = {1, 2};
  EXPECT_THAT(parseError(j.dump()), HasSubstr("mesh.faces[7]"));
}

TEST(Project, InvalidEmbeddedMeshIsRefused) {
  nlohmann::json j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["mesh"]["faces"][3] = {0, 0, 1};
  EXPECT_THAT(parseError(j.dump()), HasSubstr("embedded mesh: face 3 uses vertex 0 more than once"));
  j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["mesh"]["vertices"][5] = {0.0, nullptr, 1.0};  // how NaN comes out of a JSON writer
  EXPECT_THAT(parseError(j.dump()), HasSubstr("mesh.vertices[5]"));
}

TEST(Project, OutOfRangeParametersAreRefused) {
  nlohmann::json j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["parameters"]["rod_radius"] = -1.0;
  EXPECT_THAT(parseError(j.dump()), HasSubstr("rod radius must be a positive"));
}

TEST(Project, NumbersThatDoNotFitAreRefusedNotAborted) {
  // One mistyped key: a number too large for a double (the parser's own exception once
  // escaped and aborted the program), and integers too large for an int.
  EXPECT_THAT(parseError(R"({"format": "curvework-project", "version": 1, "x": 1e30812})"),
              HasSubstr("malformed project JSON: [json.exception.out_of_range.406] number overflow"));
  nlohmann::json j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["mesh"]["faces"][2][1] = 4294967297;  // would wrap to 1 through an int cast
  EXPECT_THAT(parseError(j.dump()), HasSubstr("mesh.faces[2] is out of range (4294967297)"));
  j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["parameters"]["display_subdivision_level"] = 1e300;
  EXPECT_THAT(parseError(j.dump()), HasSubstr("display_subdivision_level must be between 0 and"));
  j = nlohmann::json::parse(projectToJson(bunnyProject()));
  j["version"] = 9223372036854775807;
  EXPECT_THAT(parseError(j.dump()), HasSubstr("newer than this Curvework reads"));
  EXPECT_THAT(loadError(cw::test::dataFile("regressions/number-overflow.cwk")), HasSubstr("number overflow"));
}

TEST(Project, LoadOfAMissingFileSaysSo) {
  EXPECT_THROW(loadProject("/nonexistent/folder/x.cwk"), InputError);
}
