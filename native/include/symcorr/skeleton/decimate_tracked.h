#pragma once
/// \file decimate_tracked.h
/// \brief Quadric edge-collapse decimation that remembers where every input vertex went.
/// \ingroup skeleton

#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Output of `decimate_tracked`.
struct DecimatedMesh {
  TriangleMesh mesh;              ///< decimated mesh (compacted indices)
  std::vector<int> vertex_map;    ///< #V_in: output vertex that each input vertex was collapsed into
};

/// \brief Decimate a manifold triangle mesh to about `target_vertices` vertices
/// with OpenMesh's quadric decimater (normal flips forbidden). Every input
/// vertex is mapped to the surviving vertex it was collapsed into, following
/// the collapse chain, so per-vertex data can be carried over exactly.
/// Collapses that would create a triangle with aspect ratio above
/// `max_aspect_ratio` are refused (0 = no limit): the contraction behaves
/// badly on slivers (a symmetric shape then gets an asymmetric skeleton).
/// Meshes already at or below the target are returned unchanged (identity map).
/// \throw TopologyError when the mesh is not manifold (cannot be built in OpenMesh).
DecimatedMesh decimate_tracked(const TriangleMesh& mesh, int target_vertices, double max_aspect_ratio = 5.0);

}  // namespace symcorr
