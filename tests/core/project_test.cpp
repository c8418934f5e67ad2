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

TEST(ProjectSettings, AnalysisAndCameraRoundTripExactly) {
  Project p = bunnyProject();
  AnalysisParameters a;
  a.searchRadiusMm = 3.25;
  a.modeCount = 12;
  a.youngsModulusMpa = 76000;
  a.poissonRatio = 0.37;
  a.densityGPerCm3 = 10.36;
  a.rodRadiusMm = 0.4;
  CameraView c;
  c.position = {0.1, -2.0 / 3.0, 5.5};
  c.focalPoint = {0.01, 0.02, 0.03};
  c.viewUp = {0, 0, 1};
  c.viewAngleDegrees = 22.5;
  p.settings.analysis = a;
  p.settings.camera = c;
  const Project back = projectFromJson(projectToJson(p));
  ASSERT_TRUE(back.settings.analysis && back.settings.camera);
  EXPECT_TRUE(*back.settings.analysis == a);
  EXPECT_TRUE(*back.settings.camera == c);
  EXPECT_TRUE(back == p);
}

TEST(ProjectSettings, AProjectWithoutThemWritesNoSectionAndReadsNone) {
  const Project p = bunnyProject();
  const nlohmann::json j = nlohmann::json::parse(projectToJson(p));
  EXPECT_FALSE(j.contains("settings"));
  const Project back = projectFromJson(j.dump());
  EXPECT_FALSE(back.settings.analysis);
  EXPECT_FALSE(back.settings.camera);
  // Only a camera: the analysis part stays absent.
  Project camOnly = p;
  camOnly.settings.camera = CameraView{};
  const nlohmann::json k = nlohmann::json::parse(projectToJson(camOnly));
  EXPECT_TRUE(k["settings"].contains("camera"));
  EXPECT_FALSE(k["settings"].contains("analysis"));
}

TEST(ProjectSettings, BadValuesAreRefusedByName) {
  Project p = bunnyProject();
  p.settings.analysis = AnalysisParameters{};
  p.settings.camera = CameraView{};
  const nlohmann::json good = nlohmann::json::parse(projectToJson(p));
  auto errorWith = [&](const char* part, const char* key, const nlohmann::json& value) {
    nlohmann::json j = good;
    j["settings"][part][key] = value;
    return parseError(j.dump());
  };
  EXPECT_THAT(errorWith("analysis", "poisson_ratio", 0.5), HasSubstr("settings.analysis.poisson_ratio"));
  EXPECT_THAT(errorWith("analysis", "mode_count", 2.5), HasSubstr("settings.analysis.mode_count"));
  EXPECT_THAT(errorWith("analysis", "mode_count", 1e30), HasSubstr("settings.analysis.mode_count"));
  EXPECT_THAT(errorWith("analysis", "rod_radius_mm", -1), HasSubstr("settings.analysis.rod_radius_mm"));
  EXPECT_THAT(errorWith("analysis", "density_g_per_cm3", "heavy"), HasSubstr("settings.analysis.density_g_per_cm3: must be a number"));
  EXPECT_THAT(errorWith("camera", "view_up", nlohmann::json::array({0, 0, -1})), HasSubstr("parallel"));
  EXPECT_THAT(errorWith("camera", "focal_point", nlohmann::json::array({0, 0, 1})), HasSubstr("its position is its focal point"));
  EXPECT_THAT(errorWith("camera", "position", nlohmann::json::array({0, 0})), HasSubstr("settings.camera.position"));
  EXPECT_THAT(errorWith("camera", "view_angle_degrees", 0), HasSubstr("view_angle_degrees"));
  nlohmann::json missing = good;
  missing["settings"]["camera"].erase("view_up");
  EXPECT_THAT(parseError(missing.dump()), HasSubstr("missing field 'view_up'"));
  nlohmann::json notObject = good;
  notObject["settings"] = 3;
  EXPECT_THAT(parseError(notObject.dump()), HasSubstr("settings must be an object"));
}

TEST(ProjectSettings, DefaultsTakeAShareOfThePrintedSizeAndThePrintedRodRadius) {
  const AnalysisParameters a = defaultAnalysisParameters(80.0, 0.6);
  EXPECT_DOUBLE_EQ(a.searchRadiusMm, kDefaultSearchShare * 80.0);
  EXPECT_DOUBLE_EQ(a.rodRadiusMm, 0.6);
  EXPECT_EQ(a.modeCount, AnalysisParameters{}.modeCount);
  EXPECT_NO_THROW(validateAnalysisParameters(a));
}
