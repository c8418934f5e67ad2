#pragma once
#include <string>

namespace cw::test {
inline std::string dataFile(const std::string& rel) { return std::string(CURVEWORK_TEST_DATA_DIR) + "/" + rel; }
inline std::string sampleFile(const std::string& name) {
  return std::string(CURVEWORK_RESOURCES_DIR) + "/samples/" + name;
}
}  // namespace cw::test
