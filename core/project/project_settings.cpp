#include "core/project/project_settings.h"

#include "core/util/input_error.h"
#include "core/util/json_text.h"

#include <cmath>
#include <string>

namespace cw::core {
namespace {

using nlohmann::json;

/** A camera closer than this (relative to its distance) to parallel view-up cannot be rebuilt. */
constexpr double kMinViewUpSine = 1e-6;
constexpr double kMinViewAngle = 1.0, kMaxViewAngle = 179.0;

[[noreturn]] void refuse(const std::string& where, const std::string& what) {
  throw InputError("settings." + where + ": " + what);
}

double number(const json& obj, const char* name, const std::string& where) {
  auto it = obj.find(name);
  if (it == obj.end()) refuse(where, std::string("missing field '") + name + "'");
  if (!it->is_number()) refuse(where + "." + name, "must be a number");
  return it->get<double>();
}

std::array<double, 3> vector3(const json& obj, const char* name, const std::string& where) {
  auto it = obj.find(name);
  if (it == obj.end()) refuse(where, std::string("missing field '") + name + "'");
  if (!it->is_array() || it->size() != 3) refuse(where + "." + name, "must be [x, y, z]");
  std::array<double, 3> v{};
  for (int c = 0; c < 3; ++c) {
    if (!(*it)[c].is_number()) refuse(where + "." + name, "has a non-numeric or non-finite coordinate");
    v[c] = (*it)[c].get<double>();
  }
  return v;
}

bool finite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

AnalysisParameters analysisFromJson(const json& j) {
  if (!j.is_object()) refuse("analysis", "must be an object");
  AnalysisParameters a;
  a.searchRadiusMm = number(j, "search_radius_mm", "analysis");
  const double modes = number(j, "mode_count", "analysis");
  if (!(modes >= 1 && modes <= kMaxAnalysisModes) || modes != std::floor(modes))  // before the cast
    refuse("analysis.mode_count", "must be a whole number from 1 to " + std::to_string(kMaxAnalysisModes));
  a.modeCount = static_cast<int>(modes);
  a.youngsModulusMpa = number(j, "youngs_modulus_mpa", "analysis");
  a.poissonRatio = number(j, "poisson_ratio", "analysis");
  a.densityGPerCm3 = number(j, "density_g_per_cm3", "analysis");
  a.rodRadiusMm = number(j, "rod_radius_mm", "analysis");
  validateAnalysisParameters(a);
  return a;
}

CameraView cameraFromJson(const json& j) {
  if (!j.is_object()) refuse("camera", "must be an object");
  CameraView c;
  c.position = vector3(j, "position", "camera");
  c.focalPoint = vector3(j, "focal_point", "camera");
  c.viewUp = vector3(j, "view_up", "camera");
  c.viewAngleDegrees = number(j, "view_angle_degrees", "camera");
  validateCameraView(c);
  return c;
}

}  // namespace

AnalysisParameters defaultAnalysisParameters(double printedSizeMm, double printedRodRadiusMm) {
  AnalysisParameters a;
  a.searchRadiusMm = kDefaultSearchShare * printedSizeMm;
  a.rodRadiusMm = printedRodRadiusMm;
  return a;
}

void validateAnalysisParameters(const AnalysisParameters& a) {
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0) refuse(std::string("analysis.") + name, "must be a positive finite number");
  };
  positive(a.searchRadiusMm, "search_radius_mm");
  positive(a.youngsModulusMpa, "youngs_modulus_mpa");
  positive(a.densityGPerCm3, "density_g_per_cm3");
  positive(a.rodRadiusMm, "rod_radius_mm");
  if (a.modeCount < 1 || a.modeCount > kMaxAnalysisModes)
    refuse("analysis.mode_count", "must be a whole number from 1 to " + std::to_string(kMaxAnalysisModes));
  if (!(a.poissonRatio > -1.0 && a.poissonRatio < 0.5))
    refuse("analysis.poisson_ratio", "must lie strictly between -1 and 0.5");
}

void validateCameraView(const CameraView& c) {
  if (!finite(c.position) || !finite(c.focalPoint) || !finite(c.viewUp)) refuse("camera", "holds a non-finite number");
  const std::array<double, 3> d{c.focalPoint[0] - c.position[0], c.focalPoint[1] - c.position[1],
                                c.focalPoint[2] - c.position[2]};
  const double distance = norm(d), up = norm(c.viewUp);
  if (!(distance > 0)) refuse("camera", "its position is its focal point");
  if (!(up > 0)) refuse("camera.view_up", "must not be zero");
  const std::array<double, 3> cross{d[1] * c.viewUp[2] - d[2] * c.viewUp[1], d[2] * c.viewUp[0] - d[0] * c.viewUp[2],
                                    d[0] * c.viewUp[1] - d[1] * c.viewUp[0]};
  if (norm(cross) < kMinViewUpSine * distance * up) refuse("camera.view_up", "must not be parallel to the view direction");
  if (!(c.viewAngleDegrees >= kMinViewAngle && c.viewAngleDegrees <= kMaxViewAngle))
    refuse("camera.view_angle_degrees", "must be between 1 and 179");
}

json projectSettingsToJson(const ProjectSettings& s) {
  json j = json::object();
  if (const auto& a = s.analysis) {
    j["analysis"] = {{"search_radius_mm", a->searchRadiusMm}, {"mode_count", a->modeCount},
                     {"youngs_modulus_mpa", a->youngsModulusMpa}, {"poisson_ratio", a->poissonRatio},
                     {"density_g_per_cm3", a->densityGPerCm3}, {"rod_radius_mm", a->rodRadiusMm}};
  }
  if (const auto& c = s.camera) {
    j["camera"] = {{"position", c->position}, {"focal_point", c->focalPoint}, {"view_up", c->viewUp},
                   {"view_angle_degrees", c->viewAngleDegrees}};
  }
  return j;
}

ProjectSettings projectSettingsFromJson(const json& j) {
  if (!j.is_object()) throw InputError("project.settings must be an object");
  ProjectSettings s;
  if (auto a = j.find("analysis"); a != j.end()) s.analysis = analysisFromJson(*a);
  if (auto c = j.find("camera"); c != j.end()) s.camera = cameraFromJson(*c);
  return s;
}

}  // namespace cw::core
