#pragma once
#include "core/mesh/polygon_soup.h"

#include <string>
#include <vector>

namespace cw::core {

/** What a repair changed, each count for the designer to read before accepting it. */
struct MeshRepairReport {
  int mergedVertices = 0;          ///< duplicates of another vertex's position
  int degenerateFaces = 0;         ///< faces that repeat a vertex, or have (almost) no area
  int duplicateFaces = 0;          ///< faces on the same vertices as another
  int splitVertices = 0;           ///< copies made where several sheets met at a vertex or edge
  int flippedFaces = 0;            ///< turned to agree with their neighbours
  int isolatedVertices = 0;        ///< used by no face
  int filledHoles = 0;
  bool changed() const;
  /** One phrase per kind of change, e.g. "removed 3 zero-area faces". */
  std::vector<std::string> changes() const;
  /** The changes in one line, or "nothing to repair". */
  std::string summary() const;
};

struct MeshRepairOptions {
  /** Close border loops of at most this many edges (0: leave holes open). */
  int fillHolesUpTo = 0;
};

/** Repairs what mesh tools repair, with CGAL's Polygon Mesh Processing: merges duplicate
 *  vertices, removes faces that repeat a vertex or have no area and duplicated faces, splits
 *  vertices and edges where several sheets of surface meet (each sheet gets its own copy),
 *  orients the faces consistently (outward when the surface is closed), drops isolated vertices,
 *  and optionally fills small holes. The rest of the surface is kept as it was. Indices out of
 *  range and non-finite coordinates are not repairable: InputError. The result still has to be
 *  validated (controlMeshFromSoup), which says what, if anything, is still wrong. */
PolygonSoup repairSoup(const PolygonSoup& soup, const MeshRepairOptions& options, MeshRepairReport* report);

}  // namespace cw::core
