#pragma once
/// \file extract_skeleton.h
/// \brief Automatic curve-skeleton extraction for arbitrary (possibly broken) meshes.
/// \ingroup skeleton
///
/// Pipeline (see docs/skeleton.md): validate → split into face components →
/// per significant component build a closed manifold proxy (as is, holes
/// filled, or level-set remeshed) → decimate with vertex tracking →
/// CGAL mean-curvature-flow skeleton → clean-up → map every ORIGINAL vertex to
/// a node → join the components' skeletons by their closest nodes.

#include <string>
#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/core/progress.h"
#include "symcorr/core/timer.h"
#include "symcorr/core/validate_mesh.h"
#include "symcorr/skeleton/mcf_skeleton.h"
#include "symcorr/skeleton/skeleton.h"
#include "symcorr/skeleton/skeleton_cleanup.h"

namespace symcorr {

/// How the closed proxy of a component is obtained.
enum class ProxyMode {
  Auto,     ///< as is when closed and manifold, else fill holes, else level-set remesh
  LevelSet  ///< always level-set remesh (robust, loses detail below the voxel size)
};

/// Options of `extract_skeleton`. Lengths are relative to the bounding-box diagonal D.
struct SkeletonOptions {
  McfOptions mcf;                          ///< CGAL contraction parameters (CGAL defaults)
  SkeletonCleanupOptions cleanup;          ///< spur / duplicate removal thresholds
  ProxyMode proxy_mode = ProxyMode::Auto;  ///< proxy strategy; default Auto
  int proxy_target_vertices = 3000;        ///< decimate each proxy to about this many vertices (0 = never); default 3000
  /// A mesh with more vertices is first decimated to half this many (`decimate_tracked_frame_free`)
  /// and its skeleton extracted from that copy, the vertex map composed back to the input; 0 =
  /// never. Default 120000: TOSCA's figures (up to 52565 vertices), and the harness's composites of
  /// two of them (105130), keep every vertex; a coarser copy (30k vertices) moves the geodesic
  /// distance profiles by more than the vote's 1 % scale and loses correct matches on them
  /// (docs/changelog.md). `prepare_shape` runs its surface stages on the same copy.
  int max_input_vertices = 120000;
  double decimation_max_aspect = 5.0;      ///< refuse decimation collapses creating triangles of higher aspect ratio; default 5
  int max_hole_edges = 400;                ///< holes with more boundary edges go to the level-set path; default 400
  double level_set_voxel_ratio = 1.0 / 150.0;  ///< voxel size of the level-set proxy, × D; default 1/150
  double min_component_area_ratio = 0.01;  ///< components below this fraction of the largest component's area get
                                           ///< no skeleton of their own (their vertices join the nearest node; the
                                           ///< result's messages say how many); default 0.01
  bool canonical_frame = true;             ///< run on a copy in the surface's own frame (core/surface_frame.h), in
                                           ///< bounding-box units snapped to a 2^-20 grid, so rotated, moved and
                                           ///< scaled copies of a mesh give the same skeleton (and tiny meshes are not
                                           ///< coarsened by CGAL's absolute tolerances); default true
  ProgressCallback progress;               ///< optional progress callback (stage, fraction)
};

/// \brief Check every numeric option of `options` (the contraction's, the clean-up's and the
/// proxy's) against its valid range; `extract_skeleton` calls it first.
/// \throw InvalidInputError naming the option, its range and the value.
void validate_options(const SkeletonOptions& options);

/// How one mesh component was processed.
struct ComponentReport {
  int faces = 0;            ///< faces of the component in the input
  double area = 0.0;        ///< its area
  std::string proxy;        ///< "direct", "holes-filled", "level-set" or "absorbed" (too small)
  int proxy_vertices = 0;   ///< vertices of the proxy given to the contraction (after decimation)
  int nodes = 0;            ///< skeleton nodes after clean-up
};

/// Result of `extract_skeleton`.
struct SkeletonResult {
  Skeleton skeleton;                         ///< the skeleton, `vertex_node` covers every input vertex
  MeshReport mesh_report;                    ///< what validation found
  std::vector<ComponentReport> components;   ///< one entry per face component of the input
  CleanupStats cleanup;                      ///< summed clean-up statistics
  StageTimings timings;                      ///< per-stage wall times (ms)
  std::vector<std::string> messages;         ///< notes for the user (repairs done, components joined, ...)
};

/// \brief Extract the curve skeleton of `mesh`.
/// \throw InvalidInputError when the mesh is unusable (see `validate_mesh`).
/// \throw TopologyError when no component could be skeletonized (no closed proxy could be
/// built, or the contraction failed on every proxy; the message carries the first failure).
SkeletonResult extract_skeleton(const TriangleMesh& mesh, const SkeletonOptions& options = {});

}  // namespace symcorr
