#pragma once
// A painted region of a control mesh as a file: {"vertices": [i, j, ...]}, the indices of the
// control vertices inside it (docs/file-format.md).
#include <string>
#include <vector>

namespace cw::core {

/** One flag per vertex of a mesh of `vertexCount` vertices. Throws InputError naming the
 *  problem: not JSON, no "vertices" list, an index that is not a whole number in range. */
std::vector<char> regionFromJson(const std::string& text, int vertexCount);
std::vector<char> readRegionFile(const std::string& path, int vertexCount);
std::string regionToJson(const std::vector<char>& region);

}  // namespace cw::core
