#include "core/analogy/region_file.h"

#include "core/util/input_error.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace cw::core {

std::vector<char> regionFromJson(const std::string& text, int vertexCount) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("the region is not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("vertices") || !j["vertices"].is_array())
    throw InputError("the region needs a \"vertices\" list of control vertex indices");
  std::vector<char> region(static_cast<std::size_t>(std::max(0, vertexCount)), 0);
  for (std::size_t k = 0; k < j["vertices"].size(); ++k) {
    const nlohmann::json& v = j["vertices"][k];
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() >= vertexCount)
      throw InputError("region entry " + std::to_string(k) + " (" + v.dump() + ") is not a vertex index below " +
                       std::to_string(vertexCount));
    region[static_cast<std::size_t>(v.get<long long>())] = 1;
  }
  return region;
}

std::vector<char> readRegionFile(const std::string& path, int vertexCount) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read the region file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return regionFromJson(text.str(), vertexCount);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

std::string regionToJson(const std::vector<char>& region) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t v = 0; v < region.size(); ++v)
    if (region[v]) list.push_back(v);
  return nlohmann::json{{"vertices", list}}.dump() + "\n";
}

}  // namespace cw::core
