#include "core/project/info_report.h"

#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_topology.h"
#include "core/project/project.h"

#include <filesystem>
#include <nlohmann/json.hpp>

namespace cw::core {

nlohmann::json meshInfoJson(const ControlMesh& mesh, const MeshBuildNotes& notes) {
  const MeshTopology t = analyzeTopology(mesh);
  nlohmann::json valence = nlohmann::json::object();
  for (const auto& [k, n] : t.valenceHistogram) valence[std::to_string(k)] = n;
  nlohmann::json findings = nlohmann::json::array();
  for (const auto& m : notes.messages) findings.push_back(m);
  if (!t.closed) findings.push_back(std::to_string(t.boundaryLoops) + " boundary loop(s): the surface is open");
  if (t.components > 1) findings.push_back(std::to_string(t.components) + " separate components");
  const Eigen::Vector3d diag = t.bboxMax - t.bboxMin;
  return {
      {"vertices", t.vertexCount},
      {"faces", t.faceCount},
      {"edges", t.edgeCount},
      {"boundary_edges", t.boundaryEdgeCount},
      {"boundary_loops", t.boundaryLoops},
      {"components", t.components},
      {"closed", t.closed},
      {"euler_characteristic", t.eulerCharacteristic},
      {"genus", t.genus ? nlohmann::json(*t.genus) : nlohmann::json(nullptr)},
      {"valence_histogram", valence},
      {"bounding_box",
       {{"min", {t.bboxMin.x(), t.bboxMin.y(), t.bboxMin.z()}},
        {"max", {t.bboxMax.x(), t.bboxMax.y(), t.bboxMax.z()}},
        {"diagonal", diag.norm()}}},
      {"valid", true},
      {"findings", findings},
  };
}

nlohmann::json sketchInfoJson(const Sketch& sketch) {
  nlohmann::json curves = nlohmann::json::array(), points = nlohmann::json::array();
  for (std::size_t i = 0; i < sketch.curves.size(); ++i) {
    const SketchCurve& c = sketch.curves[i];
    curves.push_back({{"index", i},
                      {"closed", c.closed},
                      {"control_points", c.count()},
                      {"length", arcLength(c, 0, c.parameterEnd())},
                      {"connections", sketch.connectionParameters(static_cast<int>(i)).size()}});
  }
  for (const SketchConnection& c : sketch.connections) {
    const Eigen::Vector3d p = sketch.curves[static_cast<std::size_t>(c.a)].point(c.ta);
    points.push_back({{"a", c.a}, {"ta", c.ta}, {"b", c.b}, {"tb", c.tb}, {"point", {p.x(), p.y(), p.z()}}});
  }
  return {{"curve_count", sketch.curves.size()},
          {"connection_count", sketch.connections.size()},
          {"patch_count", sketch.patches.size()},
          {"curves", curves},
          {"connection_points", points}};
}

nlohmann::json fileInfoJson(const std::string& path, const MeshImportOptions& options) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".cwk") {
    const Project p = loadProject(path);
    nlohmann::json j = meshInfoJson(p.mesh, {});
    j["kind"] = "project";
    j["file"] = std::filesystem::path(path).filename().string();
    j["mesh_source"] = p.meshSource;
    j["library_curves"] = p.library.size();
    j["network_curves"] = p.network.curveCount();
    j["connections"] = p.network.connections().size();
    j["sketch"] = sketchInfoJson(p.sketch);
    return j;
  }
  const MeshImportResult r = importMesh(path, options);
  nlohmann::json j = meshInfoJson(r.mesh, r.notes);
  if (options.repair) j["repaired"] = r.repair.summary();
  j["kind"] = "mesh";
  j["file"] = std::filesystem::path(path).filename().string();
  j["format"] = r.format;
  return j;
}

}  // namespace cw::core
