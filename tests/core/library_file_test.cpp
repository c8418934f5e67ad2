// .cwlib files and the library embedded in a project.
#include "core/library/curve_library.h"
#include "core/library/presets.h"
#include "core/mesh/sample_meshes.h"
#include "core/project/info_report.h"
#include "core/project/project.h"
#include "core/util/input_error.h"

#include <filesystem>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace cw::core;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

CurveLibrary someLibrary() {
  CurveLibrary lib;
  lib.curves = allPresets();
  lib.curves[2].sampleCount = 77;
  lib.curves[3].spline = SplineType::BSpline;
  lib.curves[4].controlPoints.push_back({0.1 / 3, -2.0 / 7});  // not exactly representable in decimal
  LibraryCurve stub;  // a curve being drawn: too few points to sample, still kept
  stub.name = "stub";
  stub.controlPoints = {{0.25, 0.5}};
  lib.curves.push_back(stub);
  return lib;
}

std::string libraryError(const std::string& text) {
  try {
    libraryFileFromText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(LibraryFile, SaveThenLoadIsBitIdentical) {
  const CurveLibrary lib = someLibrary();
  const auto path = std::filesystem::temp_directory_path() / "curvework_lib_rt.cwlib";
  saveLibrary(lib, path.string());
  const CurveLibrary back = loadLibrary(path.string());
  std::filesystem::remove(path);
  EXPECT_TRUE(back == lib);
  EXPECT_EQ(back.curves[4].controlPoints.back().x(), 0.1 / 3);
}

TEST(LibraryFile, CarriesFormatVersionAndReadableFields) {
  const nlohmann::json j = nlohmann::json::parse(libraryFileToText(someLibrary()));
  EXPECT_EQ(j["format"], "curvework-library");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["curves"][0]["name"], "Circle");
  EXPECT_EQ(j["curves"][0]["closed"], true);
  EXPECT_EQ(j["curves"][0]["spline"], "bspline");
  EXPECT_EQ(j["curves"][0]["sample_count"], 39);
  EXPECT_EQ(j["curves"][0]["control_points"].size(), 12u);
  EXPECT_EQ(j["curves"][5]["name"], "Heart");
  EXPECT_EQ(j["curves"][5]["spline"], "catmull-rom");
}

TEST(LibraryFile, BadFilesAreRefusedNamingCurveAndField) {
  nlohmann::json j = nlohmann::json::parse(libraryFileToText(someLibrary()));
  auto with = [&](auto change) {
    nlohmann::json k = j;
    change(k);
    return libraryError(k.dump());
  };
  EXPECT_THAT(with([](auto& k) { k["version"] = 2; }), HasSubstr("newer than this Curvework reads"));
  EXPECT_THAT(with([](auto& k) { k["format"] = "curvework-project"; }), HasSubstr("not a Curvework curve library"));
  EXPECT_THAT(with([](auto& k) { k["curves"][1]["spline"] = "nurbs"; }),
              HasSubstr("library.curves[1] ('Ellipse'): unknown spline type 'nurbs'"));
  EXPECT_THAT(with([](auto& k) { k["curves"][2]["control_points"][3][1] = nullptr; }),
              HasSubstr("library.curves[2] ('Euler spiral').control_points[3] must be [x, y]"));
  EXPECT_THAT(with([](auto& k) { k["curves"][0].erase("closed"); }), HasSubstr("missing field 'closed'"));
  EXPECT_THAT(with([](auto& k) { k["curves"][0]["sample_count"] = 2; }), HasSubstr("sample count 2 is outside 3..5000"));
  EXPECT_THAT(with([](auto& k) { k["curves"][0]["name"] = ""; }), HasSubstr("needs a name"));
  EXPECT_THAT(libraryError("{\"format\": \"curvework-library\", \"version\": 1, \"curves\": [}"),
              HasSubstr("malformed library JSON at byte"));
  EXPECT_THAT(libraryError("{\"format\": \"curvework-library\", \"version\": 1, \"curves\": [1e400]}"),
              HasSubstr("number overflow"));
  EXPECT_THAT(with([](auto& k) { k["curves"][0]["sample_count"] = 4294967336; }), HasSubstr("sample_count is out of range"));
  EXPECT_THAT(with([](auto& k) { k["curves"] = "none"; }), Not(HasSubstr("(no error)")));
}

TEST(ProjectLibrary, ProjectEmbedsItsLibrary) {
  Project p;
  p.mesh = makeIcosphere(1);
  p.meshSource = "icosphere";
  p.library = someLibrary();
  const auto path = std::filesystem::temp_directory_path() / "curvework_lib_project.cwk";
  saveProject(p, path.string());
  const Project back = loadProject(path.string());
  EXPECT_TRUE(back.library == p.library);
  EXPECT_TRUE(back == p);
  // info reports the real number of library curves.
  EXPECT_EQ(fileInfoJson(path.string())["library_curves"], 11);
  std::filesystem::remove(path);
}

TEST(ProjectLibrary, VersionOneProjectWithoutLibraryLoadsWithAnEmptyOne) {
  Project p;
  p.mesh = makeIcosphere(1);
  nlohmann::json j = nlohmann::json::parse(projectToJson(p));
  ASSERT_TRUE(j.contains("library"));
  j.erase("library");
  j["version"] = 1;  // as a version 1 file written before the library existed
  const Project back = projectFromJson(j.dump());
  EXPECT_TRUE(back.library.empty());
}

TEST(ProjectLibrary, BadEmbeddedCurveIsNamed) {
  Project p;
  p.mesh = makeIcosphere(1);
  p.library.curves = {makePreset("Heart")};
  nlohmann::json j = nlohmann::json::parse(projectToJson(p));
  j["library"]["curves"][0]["closed"] = "yes";
  try {
    projectFromJson(j.dump());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("library.curves[0] ('Heart').closed must be true or false"));
  }
}

TEST(CurveLibrary, UniqueNameCountsUp) {
  CurveLibrary lib;
  lib.curves = {makePreset("Heart"), makePreset("Heart")};
  lib.curves[1].name = "Heart 2";
  EXPECT_EQ(lib.uniqueName("Heart"), "Heart 3");
  EXPECT_EQ(lib.uniqueName("Wave"), "Wave");
}
