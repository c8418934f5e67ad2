#pragma once
#include "core/mesh/control_mesh.h"

namespace cw::core {

/** Icosahedron inscribed in the unit sphere, split `levels` times (each triangle into four)
 *  with the new vertices pushed onto the sphere. levels = 2 gives 162 vertices. */
ControlMesh makeIcosphere(int levels);

/** Torus around the z axis: `ringSegments` around the big circle, `tubeSegments` around the tube. */
ControlMesh makeTorus(double majorRadius, double minorRadius, int ringSegments, int tubeSegments);

/** A flat-ish open disk patch (one boundary loop): `rings` rings of a hexagonal fan around the
 *  centre, gently domed by `dome` so it is not planar. */
ControlMesh makeDiskPatch(int rings, double dome);

}  // namespace cw::core
