#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>

namespace cw::app {

/** Where the bundled samples live: $CURVEWORK_RESOURCES, else next to the build tree the
 *  executable came from, else the source tree it was configured from. */
inline std::filesystem::path resourcesDir() {
  if (const char* env = std::getenv("CURVEWORK_RESOURCES"); env && *env) return env;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (auto dir = exe.parent_path(); !dir.empty() && dir != dir.root_path(); dir = dir.parent_path())
      if (std::filesystem::exists(dir / "resources" / "samples" / "bunny.obj")) return dir / "resources";
  }
  return CURVEWORK_SOURCE_RESOURCES_DIR;
}

inline std::string sampleMesh(const std::string& name) { return (resourcesDir() / "samples" / name).string(); }

}  // namespace cw::app
