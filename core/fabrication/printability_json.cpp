#include "core/fabrication/printability_json.h"

namespace cw::core {
namespace {

nlohmann::json vec(const Eigen::Vector3d& x) { return {x.x(), x.y(), x.z()}; }

nlohmann::json nearMissJson(const NearMiss& m) {
  return {{"curve_a", m.curveA},
          {"curve_b", m.curveB},
          {"t_a_mm", m.tA},
          {"t_b_mm", m.tB},
          {"location_mm", vec(m.location())},
          {"centre_distance_mm", m.centreDistance},
          {"gap_mm", m.gap},
          {"kind", m.fused() ? "fused" : "thin gap"}};
}

nlohmann::json partJson(const SolidPart& p, bool main) {
  return {{"curves", p.curves},
          {"volume_mm3", p.volume},
          {"centre_mm", vec(p.centre)},
          {"extent_mm", p.extent},
          {"main", main}};
}

}  // namespace

nlohmann::json printabilityJson(const PrintabilityReport& r, const SolidCheck& c) {
  nlohmann::json parts = nlohmann::json::array(), loose = nlohmann::json::array(), misses = nlohmann::json::array();
  for (std::size_t i = 0; i < r.parts.size(); ++i) {
    parts.push_back(partJson(r.parts[i], i == 0));
    if (i > 0) loose.push_back(partJson(r.parts[i], false));
  }
  for (const NearMiss& m : r.nearMisses) misses.push_back(nearMissJson(m));
  return {{"size_mm", vec(r.boxMax - r.boxMin)},
          {"bounding_box_mm", {{"min", vec(r.boxMin)}, {"max", vec(r.boxMax)}}},
          {"volume_mm3", r.volume},
          {"surface_area_mm2", r.area},
          {"triangles", r.triangles},
          {"vertices", r.vertices},
          {"components", r.parts.size()},
          {"parts", parts},
          {"loose_parts", loose},
          {"loose_parts_left_out", r.looseDropped},
          {"rod_diameter_mm", r.minRodDiameter},
          {"min_feature_mm", r.minFeature},
          {"below_min_feature", r.minRodDiameter < r.minFeature},
          {"gap_mm", r.gap},
          {"near_misses", misses},
          {"warnings", r.warnings},
          {"checks",
           {{"manifold", c.manifold},
            {"closed", c.closed},
            {"outward_oriented", c.outwardOriented},
            {"self_intersecting", c.selfIntersecting},
            {"positive_volume", c.volume > 0}}},
          {"voxel_mm", r.voxel},
          {"attempts", r.attempts},
          {"voids_filled", r.voidsFilled},
          {"adaptivity", r.adaptivity},
          {"projected", r.projected},
          {"model_size_mm", r.modelSize},
          {"millimetres_per_unit", r.millimetresPerUnit},
          {"curves", r.curves},
          {"connections", r.connections}};
}

}  // namespace cw::core
