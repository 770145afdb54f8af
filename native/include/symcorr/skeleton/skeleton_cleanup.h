#pragma once
/// \file skeleton_cleanup.h
/// \brief Removal of tiny spurs and near-duplicate nodes from a raw skeleton.
/// \ingroup skeleton

#include "symcorr/core/mesh.h"
#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// Clean-up thresholds. Lengths are relative to the mesh's bounding-box diagonal D.
struct SkeletonCleanupOptions {
  double merge_length_ratio = 0.004;  ///< contract edges shorter than this × D (near-duplicate nodes); default 0.004
  double spur_length_ratio = 0.02;    ///< remove terminal branches shorter than this × D; default 0.02
  double spur_radius_factor = 1.0;    ///< ... or shorter than this × the radius of the junction they hang from
                                      ///<     (the tip stays inside the body); default 1.0
};

/// What the clean-up did.
struct CleanupStats {
  int merged_nodes = 0;    ///< nodes removed by contracting short edges
  int removed_spurs = 0;   ///< terminal branches removed
  int removed_nodes = 0;   ///< nodes removed with those branches
};

/// \brief Clean `skel` in place: contract short edges (position = vertex-count
/// weighted mean), then repeatedly remove the shortest qualifying spur (its
/// vertices go to the junction it hangs from) while the junction keeps degree >= 3.
/// Vertex assignments follow the merges; radii and kinds are recomputed.
/// Joint edges (`edge_is_joint`) are never contracted and do not count as branches.
/// Node order after compaction follows the original order (deterministic).
CleanupStats cleanup_skeleton(Skeleton& skel, const TriangleMesh& mesh, double bbox_diagonal,
                              const SkeletonCleanupOptions& options = {});

}  // namespace symcorr
