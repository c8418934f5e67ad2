#pragma once
#include "core/mesh/polygon_soup.h"

#include <string>

namespace cw::core {

/** Checks a mesh file's declared structure before a reader allocates anything for it or walks
 *  it: the counts in an OFF, PLY or binary STL header against the file's size, and, for an
 *  ASCII PLY, every element line against the properties the header declares (OpenMesh's reader
 *  reads tokens, not lines, so one missing or extra token puts every later element out of step,
 *  and a vertex coordinate read as a face's corner count can make it run for minutes).
 *  Throws InputError naming the file, the line or element and what the header said. */
void precheckMeshBytes(const std::string& bytes, const std::string& ext, const std::string& file);

/** Our own OFF reader (text, and plain binary OFF), strict about its structure: see the .cpp for
 *  why it is not OpenMesh's. Indices are left unchecked for validation to name. */
PolygonSoup readOff(const std::string& bytes, const std::string& file);

/** Whether an OFF file says BINARY on its first line (its zero bytes alone do not make it so). */
bool offIsBinary(const std::string& bytes);

}  // namespace cw::core
