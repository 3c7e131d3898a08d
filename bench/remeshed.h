// An isotropic re-mesh of a surface (a variant kind of the duplicates test bed): CGAL's
// isotropic remeshing, the same geometry with triangles of one edge length.
#pragma once

#include "shapeprint/geometry/surface.h"

namespace shapeprint::bench {

/// `mesh` re-meshed by CGAL::Polygon_mesh_processing::isotropic_remeshing (3 iterations) to
/// edges of `edge_length`, after the polygon soup is repaired and oriented (non-manifold
/// vertices duplicated), so any mesh a library holds goes through.
Surface remeshed(const Surface& mesh, double edge_length);

}  // namespace shapeprint::bench
