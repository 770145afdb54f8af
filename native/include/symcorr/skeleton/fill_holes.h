#pragma once
/// \file fill_holes.h
/// \brief Closing small holes of an open, manifold mesh (for the skeleton proxy).
/// \ingroup skeleton

#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Outcome of `fill_holes`.
struct HoleFillResult {
  TriangleMesh mesh;          ///< the input with patch triangles appended (same vertices)
  int holes_filled = 0;       ///< number of boundary loops triangulated
  int largest_hole_edges = 0; ///< edge count of the largest loop found
  bool ok = false;            ///< false when a loop was too large, pinched or could not be triangulated
};

/// \brief Triangulate every boundary loop of `mesh` with CGAL's
/// `triangulate_hole_polyline` (minimum-area, Delaunay-restricted search), no
/// new vertices. Patch triangles are oriented to agree with the neighbouring faces.
/// Sets `ok = false` (and leaves the mesh unchanged) when a loop has more than
/// `max_loop_edges` edges or a boundary vertex is pinched (two loops through it).
HoleFillResult fill_holes(const TriangleMesh& mesh, int max_loop_edges);

}  // namespace symcorr
