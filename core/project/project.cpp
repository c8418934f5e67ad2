#include "core/project/project.h"

#include "core/mesh/mesh_validation.h"
#include "core/solver/network_json.h"
#include "core/sketch/sketch.h"
#include "core/solver/sizing_field.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"
#include "core/util/json_text.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace cw::core {
namespace {

/** Larger levels are refused before they are converted to int (validateParameters then checks
 *  the real range). */
constexpr double kMaxStoredSubdivisionLevel = 100;

using nlohmann::json;

const json& field(const json& obj, const char* name, const char* where) {
  auto it = obj.find(name);
  if (it == obj.end()) throw InputError(std::string(where) + ": missing field '" + name + "'");
  return *it;
}

double number(const json& obj, const char* name, const char* where) {
  const json& v = field(obj, name, where);
  if (!v.is_number()) throw InputError(std::string(where) + "." + name + " must be a number");
  return v.get<double>();
}

ControlMesh meshFromJson(const json& j) {
  if (!j.is_object()) throw InputError("mesh must be an object");
  const json& vs = field(j, "vertices", "mesh");
  const json& fs = field(j, "faces", "mesh");
  if (!vs.is_array() || !fs.is_array()) throw InputError("mesh.vertices and mesh.faces must be arrays");
  ControlMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(vs.size()), 3);
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const json& v = vs[i];
    if (!v.is_array() || v.size() != 3)
      throw InputError("mesh.vertices[" + std::to_string(i) + "] must be [x, y, z]");
    for (int c = 0; c < 3; ++c) {
      // JSON has no NaN; nlohmann writes non-finite numbers as null.
      if (!v[c].is_number())
        throw InputError("mesh.vertices[" + std::to_string(i) + "] has a non-numeric or non-finite coordinate");
      m.vertices(static_cast<Eigen::Index>(i), c) = v[c].get<double>();
    }
  }
  m.faces.resize(static_cast<Eigen::Index>(fs.size()), 3);
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const json& f = fs[i];
    if (!f.is_array() || f.size() != 3 || !f[0].is_number_integer() || !f[1].is_number_integer() ||
        !f[2].is_number_integer())
      throw InputError("mesh.faces[" + std::to_string(i) + "] must be three integer vertex indices");
    for (int c = 0; c < 3; ++c) m.faces(static_cast<Eigen::Index>(i), c) = jsonInt(f[c], "mesh.faces[" + std::to_string(i) + "]");
  }
  if (m.vertices.rows() == 0 && m.faces.rows() == 0) return m;  // a project with no mesh yet
  try {
    validateControlMesh(m);
  } catch (const InputError& e) {
    throw InputError(std::string("embedded mesh: ") + e.what());
  }
  return m;
}

Project projectFromDocument(const json& j) {
  if (!j.is_object()) throw InputError("a project file must hold a JSON object");
  const json& fmt = field(j, "format", "project");
  if (!fmt.is_string() || fmt.get<std::string>() != kProjectFormatName)
    throw InputError("not a Curvework project (format is not '" + std::string(kProjectFormatName) + "')");
  const json& ver = field(j, "version", "project");
  if (!ver.is_number_integer() || ver.get<std::int64_t>() < 1) throw InputError("project version must be a positive integer");
  if (ver.get<std::int64_t>() > kProjectFormatVersion)
    throw InputError("project version " + std::to_string(ver.get<std::int64_t>()) +
                     " is newer than this Curvework reads (" + std::to_string(kProjectFormatVersion) +
                     "); update Curvework to open it");

  Project p;
  const json& mesh = field(j, "mesh", "project");
  p.mesh = meshFromJson(mesh);
  if (mesh.contains("source") && mesh["source"].is_string()) p.meshSource = mesh["source"].get<std::string>();
  const json& params = field(j, "parameters", "project");
  if (!params.is_object()) throw InputError("project.parameters must be an object");
  p.parameters.rodRadius = number(params, "rod_radius", "parameters");
  p.parameters.modelSizeMm = number(params, "model_size_mm", "parameters");
  const double level = number(params, "display_subdivision_level", "parameters");
  if (!(level >= 0 && level <= kMaxStoredSubdivisionLevel))  // before the cast: a huge value is undefined there
    throw InputError("parameters.display_subdivision_level must be between 0 and " +
                     std::to_string(kMaxStoredSubdivisionLevel));
  p.parameters.displaySubdivisionLevel = static_cast<int>(level);
  validateParameters(p.parameters);
  // Added within version 1: files written before the library existed simply have none.
  if (auto lib = j.find("library"); lib != j.end()) p.library = libraryFromJson(*lib, "library");
  p.network = Network(p.mesh.faceCount());
  if (auto net = j.find("network"); net != j.end()) {
    const auto curves = net->find("curves");
    if (net->is_object() && curves != net->end() && curves->is_array() && curves->empty()) {
      // No curve lives on any surface yet, so any face count fits; keep the stored one so a
      // project reads back exactly as it was written (the Document adopts its mesh's).
      p.network = networkFromJson(*net);
    } else {
      p.network = networkFromJson(*net, p.mesh.faceCount());
    }
  }
  // Added within version 1, optional: older readers ignore it, older files have none.
  if (auto sizing = j.find("sizing"); sizing != j.end()) {
    if (!sizing->is_array()) throw InputError("project.sizing must be an array of numbers");
    for (std::size_t i = 0; i < sizing->size(); ++i) {
      if (!(*sizing)[i].is_number()) throw InputError("project.sizing[" + std::to_string(i) + "] is not a number");
      p.sizing.push_back((*sizing)[i].get<double>());
    }
    validateSizing(p.sizing, p.mesh.vertexCount(), "project.sizing");
  }
  // Version 2 added the sketch; a version 1 file has none.
  if (auto sketch = j.find("sketch"); sketch != j.end()) p.sketch = sketchFromJson(*sketch);
  if (auto settings = j.find("settings"); settings != j.end()) p.settings = projectSettingsFromJson(*settings);
  return p;
}

}  // namespace

void validateParameters(const ProjectParameters& p) {
  if (!std::isfinite(p.rodRadius) || p.rodRadius <= 0)
    throw InputError("rod radius must be a positive finite number (got " + std::to_string(p.rodRadius) + ")");
  if (!std::isfinite(p.modelSizeMm) || p.modelSizeMm <= 0)
    throw InputError("model size must be a positive finite number of millimetres");
  if (p.displaySubdivisionLevel < 0 || p.displaySubdivisionLevel > 6)
    throw InputError("display subdivision level must be between 0 and 6");
}

std::string projectToJson(const Project& project) {
  json vs = json::array(), fs = json::array();
  for (int i = 0; i < project.mesh.vertexCount(); ++i)
    vs.push_back({project.mesh.vertices(i, 0), project.mesh.vertices(i, 1), project.mesh.vertices(i, 2)});
  for (int i = 0; i < project.mesh.faceCount(); ++i)
    fs.push_back({project.mesh.faces(i, 0), project.mesh.faces(i, 1), project.mesh.faces(i, 2)});
  const ProjectParameters& p = project.parameters;
  json j = {
      {"format", kProjectFormatName},
      {"version", kProjectFormatVersion},
      {"mesh", {{"source", project.meshSource}, {"vertices", vs}, {"faces", fs}}},
      {"parameters",
       {{"rod_radius", p.rodRadius},
        {"model_size_mm", p.modelSizeMm},
        {"display_subdivision_level", p.displaySubdivisionLevel}}},
  };
  j["library"] = libraryToJson(project.library);
  j["network"] = networkToJson(project.network);
  if (!project.sizing.empty()) j["sizing"] = project.sizing;
  if (!project.sketch.empty()) j["sketch"] = sketchToJson(project.sketch);
  if (project.settings != ProjectSettings{}) j["settings"] = projectSettingsToJson(project.settings);
  return j.dump(1) + "\n";
}

Project projectFromJson(const std::string& text) {
  const json j = parseJsonText(text, "project");
  return readJsonDocument("project", [&] { return projectFromDocument(j); });
}

void saveProject(const Project& project, const std::string& path) {
  writeFileAtomically(path, projectToJson(project));
}

Project loadProject(const std::string& path) {
  const std::string text = readWholeFile(path);
  try {
    return projectFromJson(text);
  } catch (const InputError& e) {
    throw InputError(std::filesystem::path(path).filename().string() + ": " + e.what());
  }
}

}  // namespace cw::core
