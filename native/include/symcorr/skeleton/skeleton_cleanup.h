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
  double spur_length_ratio = 0.01;    ///< remove terminal branches shorter than this × D; default 0.01
  double spur_radius_factor = 1.2;    ///< ... or whose surface reaches less than this × the junction radius away
                                      ///<     from the junction (the tip does not stick out of the body); default 1.2
  double junction_merge_factor = 1.0; ///< contract a path between two junctions shorter than this × the larger
                                      ///<     junction radius (one branching region = one junction); default 1.0
  bool merge_junctions_after_refinement = true; ///< apply the junction merge once more after the vertex-map
                                      ///<     refinement, with the refined radii (`extract_skeleton` only); default on
};

/// What the clean-up did.
struct CleanupStats {
  int merged_nodes = 0;    ///< nodes removed by contracting short edges
  int removed_spurs = 0;   ///< terminal branches removed
  int removed_nodes = 0;   ///< nodes removed with those branches
  int merged_junctions = 0; ///< junction pairs contracted into one junction
};

/// \brief Clean `skel` in place: contract short edges (position = vertex-count
/// weighted mean), then repeatedly remove the shortest qualifying spur (its
/// vertices go to the junction it hangs from) while the junction keeps degree >= 3.
/// A spur's extent is the largest distance from the junction to the surface
/// vertices of the spur's nodes: real limbs reach well beyond the junction
/// radius even though MCF end nodes sit one or two radii inside the tip.
/// Then contract short paths between junctions (a branching region split by
/// the contraction into several nearby degree-3 nodes becomes one junction).
/// Vertex assignments follow the merges; radii and kinds are recomputed.
/// Joint edges (`edge_is_joint`) are never contracted and do not count as branches.
/// Node order after compaction follows the original order (deterministic).
CleanupStats cleanup_skeleton(Skeleton& skel, const TriangleMesh& mesh, double bbox_diagonal,
                              const SkeletonCleanupOptions& options = {});

}  // namespace symcorr
