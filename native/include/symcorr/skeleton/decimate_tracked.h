#pragma once
/// \file decimate_tracked.h
/// \brief Quadric edge-collapse decimation that remembers where every input vertex went.
/// \ingroup skeleton

#include <functional>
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
/// The decisions are those of OpenMesh's `DecimaterT` with the Quadric,
/// AspectRatio and NormalFlipping (60°) modules, but the quadric error is
/// evaluated first and the expensive tests only for the best candidates, which
/// gives the same collapses several times faster (see the .cpp).
/// `progress`, when set, receives the fraction of collapses done (non-decreasing, ≤ 1).
/// \throw TopologyError when the mesh is not manifold (cannot be built in OpenMesh).
DecimatedMesh decimate_tracked(const TriangleMesh& mesh, int target_vertices, double max_aspect_ratio = 5.0,
                               const std::function<void(double)>& progress = {});

/// \brief `decimate_tracked` whose collapses do not depend on where the mesh stands: it runs on a
/// copy in the surface's own frame, in bounding-box units snapped to a 2^-20 grid (the working
/// copy of `extract_skeleton`), so rotated, moved and scaled copies of a mesh are decimated alike.
/// Collapses keep vertex positions, so the output's vertices are input vertices, at their input
/// positions.
DecimatedMesh decimate_tracked_frame_free(const TriangleMesh& mesh, int target_vertices, double max_aspect_ratio = 5.0,
                                          const std::function<void(double)>& progress = {});

/// \brief The same decimation through OpenMesh's `DecimaterT` itself (the
/// implementation `decimate_tracked` replaced). Slower; its output is identical.
/// Kept as the reference for tests and benchmarks.
DecimatedMesh decimate_tracked_reference(const TriangleMesh& mesh, int target_vertices,
                                         double max_aspect_ratio = 5.0);

}  // namespace symcorr
