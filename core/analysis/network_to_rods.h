#pragma once
#include "core/analysis/rod_contacts.h"
#include "core/analysis/rod_input.h"
#include "core/analysis/virtual_edges.h"
#include "core/solver/embedding_surface.h"
#include "core/solver/network.h"
#include "core/surface/geodesic_distance.h"
#include "core/surface/heat_geodesics.h"

#include <vector>

namespace cw::core {

struct NetworkRodOptions {
  /** Model scale: millimetres per model unit (the printed size of the surface over its size in
   *  the model). Must be positive. */
  double millimetresPerUnit = 1.0;
  RodMaterial material;
  /** Printed rod radius in mm; 0 takes the network's rod radius times the model scale. */
  double rodRadius = 0.0;
};

/** A Network as plain rod input in millimetres, with what is needed to go back to the surface.
 *  Input curve i is network curve i, its points the curve's vertices on the surface, its
 *  normals the surface normals there; each connection becomes a two-member junction at its
 *  two curve points (rest arc length turned into arc length along the 3D polyline). */
struct NetworkRods {
  RodNetworkInput input;
  std::vector<std::vector<SurfacePoint>> surfacePoints;  ///< per curve, per vertex
  std::vector<std::vector<double>> arcLength;            ///< per curve, mm along it at each vertex
  std::vector<RestShape> restShapes;                     ///< per curve, as in the network
  double millimetresPerUnit = 1.0;

  /** The curve vertex nearest to a site, as a surface point (error at most half an edge). */
  SurfacePoint nearestSurfacePoint(const RodSite& site) const;
  /** A site's rest arc length on its network curve (what a Connection's t measures): the same
   *  edge and fraction of it. */
  double restArcLength(const RodSite& site) const;
};

/** Contacts (see findContacts) as network connections, e.g. for "Convert contacts to
 *  connections"; no target angle. */
std::vector<Connection> contactsToConnections(const NetworkRods& rods, const std::vector<RodContact>& contacts);

/** Evaluates the network's curves on `surface` and converts them. Throws InputError for a bad
 *  scale or radius, a network with no curves, or a curve point off the surface. */
NetworkRods networkToRods(const Network& network, const EmbeddingSurface& surface,
                          const NetworkRodOptions& options = {});

/** Geodesic distances for findVirtualEdges from the heat method on the surface (one solve per
 *  source node, on `threads` threads, 0 for all cores): sites snap to their nearest curve
 *  vertex, distances come back in mm. Keeps references to both arguments, which must outlive
 *  it. Throws InputError for a negative thread count. */
GeodesicDistances surfaceGeodesics(const NetworkRods& rods, const GeodesicDistance& geodesics, int threads = 0);
/** The same from HeatGeodesics (the same heat method, the sources solved in blocks: the default). */
GeodesicDistances surfaceGeodesics(const NetworkRods& rods, const HeatGeodesics& geodesics, int threads = 0);

}  // namespace cw::core
