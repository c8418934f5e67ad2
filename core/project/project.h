#pragma once
#include "core/library/curve_library.h"
#include "core/mesh/control_mesh.h"
#include "core/project/project_settings.h"
#include "core/sketch/sketch.h"
#include "core/solver/network.h"

#include <string>
#include <vector>

namespace cw::core {

/** A new surface's printed rod radius unless Preferences say otherwise: 0.25% of the default
 *  100 mm printed size. */
inline constexpr double kDefaultPrintedRodRadiusMm = 0.25;

/** Physical and display parameters a project carries. Lengths in model units unless named. */
struct ProjectParameters {
  double rodRadius = 0.01;        ///< printed curve radius, model units
  double modelSizeMm = 100.0;     ///< the surface's bounding-box diagonal in millimetres
  int displaySubdivisionLevel = 3;
  bool operator==(const ProjectParameters&) const = default;
};

/** Everything a `.cwk` file holds. Self-contained: the control mesh is embedded. */
struct Project {
  std::string meshSource;  ///< file name the mesh came from, for display only
  ControlMesh mesh;
  ProjectParameters parameters;
  CurveLibrary library;  ///< the planar example curves; a version 1 file without one has none
  /** The curves laid out on the surface. Its face count is the mesh's; a version 1 file
   *  without one has an empty network. */
  Network network{0};
  /** The packing's sizing field: a target size per control vertex in model units (see
   *  PackSurfaceOptions::sizing); empty when none was painted. Optional in the file. */
  std::vector<double> sizing;
  /** The sketched space curves and where they meet (Sketch mode); a version 1 file has none. */
  Sketch sketch;
  /** How the project was last worked on (analysis parameters, camera); optional parts. */
  ProjectSettings settings;
  bool operator==(const Project&) const = default;
};

inline constexpr const char* kProjectFormatName = "curvework-project";
inline constexpr int kProjectFormatVersion = 2;  ///< 2 added the optional sketch

/** Serialises to the versioned JSON described in docs/file-format.md. */
std::string projectToJson(const Project& project);

/** Parses and validates; throws InputError naming the problem (malformed JSON with its
 *  position, wrong format name, a newer version, missing or ill-typed fields, an invalid mesh). */
Project projectFromJson(const std::string& text);

/** Atomic save (temp file + rename) and load. */
void saveProject(const Project& project, const std::string& path);
Project loadProject(const std::string& path);

/** Throws InputError when a parameter is non-finite or out of range. */
void validateParameters(const ProjectParameters& p);

}  // namespace cw::core
