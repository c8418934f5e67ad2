#pragma once
#include <string>

namespace cw::core {

/** Writes `contents` to `path` through a temporary file in the same folder, flushed to disk and
 *  renamed over the target, so a failed or interrupted save never damages the previous file.
 *  Throws InputError naming the path and the reason. */
void writeFileAtomically(const std::string& path, const std::string& contents);

/** Reads a whole file; throws InputError for a missing or unreadable file. */
std::string readWholeFile(const std::string& path);

}  // namespace cw::core
