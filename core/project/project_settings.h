#pragma once
#include <array>
#include <optional>

#include <nlohmann/json.hpp>

namespace cw::core {

/** The structural analysis's parameters as a project remembers them (the Analysis dock's
 *  fields). Physical units: mm, MPa, g/cm^3. Defaults: PA12 as laser sintered. */
struct AnalysisParameters {
  double searchRadiusMm = 5.0;     ///< virtual-edge search radius
  int modeCount = 20;              ///< deformation modes to compute
  double youngsModulusMpa = 1700;  ///< E
  double poissonRatio = 0.4;
  double densityGPerCm3 = 1.01;
  double rodRadiusMm = 1.0;        ///< printed rod radius
  bool operator==(const AnalysisParameters&) const = default;
};

/** A 3D view's camera in model units: where it is, what it looks at, which way is up, and its
 *  vertical view angle. */
struct CameraView {
  std::array<double, 3> position{0, 0, 1}, focalPoint{0, 0, 0}, viewUp{0, 1, 0};
  double viewAngleDegrees = 30.0;
  bool operator==(const CameraView&) const = default;
};

/** What a project remembers of how it was last worked on, besides its content: each part is
 *  optional (a file written before it existed, or a project never analysed, has none). */
struct ProjectSettings {
  std::optional<AnalysisParameters> analysis;
  std::optional<CameraView> camera;
  bool operator==(const ProjectSettings&) const = default;
};

/** Range limits the Analysis dock also enforces. */
inline constexpr int kMaxAnalysisModes = 200;

/** Without remembered settings the virtual-edge search radius is this share of the printed size. */
inline constexpr double kDefaultSearchShare = 0.05;

/** What an analysis of a project without remembered settings starts from, in the workstation and
 *  the CLI alike: the search radius kDefaultSearchShare of the printed size, the project's printed
 *  rod radius, PA12 and 20 modes. */
AnalysisParameters defaultAnalysisParameters(double printedSizeMm, double printedRodRadiusMm);

/** Throw InputError naming the field when a value is non-finite or out of range (a Poisson
 *  ratio outside [0, 0.5), a camera whose view-up is parallel to its view direction, ...). */
void validateAnalysisParameters(const AnalysisParameters& a);
void validateCameraView(const CameraView& c);

/** The "settings" object of a project file (docs/file-format.md); parts that are not set are
 *  left out. */
nlohmann::json projectSettingsToJson(const ProjectSettings& s);
/** Parses and validates; throws InputError naming the field ("settings.camera.view_up: ..."). */
ProjectSettings projectSettingsFromJson(const nlohmann::json& j);

}  // namespace cw::core
