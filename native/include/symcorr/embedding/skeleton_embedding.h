#pragma once
/// \file skeleton_embedding.h
/// \brief Pose-normalized skeleton positions by least-squares MDS, one
/// sub-skeleton at a time (thesis §3.4.1, "Spatial Configuration").
/// \ingroup embedding
///
/// The skeleton is duplicated with every weak connecter broken; the remaining
/// graph falls apart into sub-skeletons (connected components) and each is
/// embedded in R³ by SMACOF on its graph-geodesic distances. Least-squares MDS
/// of geodesic distances "spans out" the branches, so the result does not
/// depend on the articulation of the input pose (a bent leg and a straight
/// leg embed alike). Mixing parts in one MDS would be meaningless (they are at
/// infinite geodesic distance) and MDS is sensitive to topology differences,
/// hence the per-part embedding.

#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/core/timer.h"
#include "symcorr/embedding/smacof.h"
#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// Options of `embed_skeleton`.
struct SkeletonEmbeddingOptions {
  SmacofOptions smacof;            ///< per-part SMACOF options; `dimensions` must be 1..3 (unused columns are 0),
                                   ///< `init` must be `Classical`
  int max_nodes_per_part = 300;    ///< parts with more nodes embed a landmark subset and interpolate the rest (>= 2)
  bool align_principal_axes = true;///< rotate each part to its principal axes (largest variance on x)
};

/// Pose-normalized positions of a skeleton, one embedding per sub-skeleton.
struct SkeletonEmbedding {
  RowMatrixX3d positions;                    ///< #N×3 MDS positions; each part centred at its own centroid
  std::vector<int> part;                     ///< #N sub-skeleton id of each node; ids ordered by smallest node id
  int n_parts = 0;                           ///< number of sub-skeletons
  std::vector<int> part_size;                ///< #parts node count
  std::vector<int> part_landmarks;           ///< #parts nodes given to SMACOF (= part_size unless subsampled)
  std::vector<double> part_stress;           ///< #parts raw SMACOF stress of the landmark configuration
  std::vector<double> part_normalized_stress;///< #parts stress / Σ δ² of the landmarks
  std::vector<int> part_iterations;          ///< #parts Guttman transforms performed
  std::vector<bool> part_converged;          ///< #parts SMACOF stopped by its tolerance
  StageTimings timings;                      ///< "geodesics", "smacof", "interpolation" (ms)
  double total_ms = 0.0;                     ///< wall time of the whole call
};

/// \brief Least-squares MDS embedding of each sub-skeleton (weak connecters broken).
///
/// **Parts.** Edges with `edge_broken[e]` set are removed; the connected
/// components of what remains are the parts, numbered by their smallest node
/// id. Dissimilarities are the graph geodesic distances along the remaining
/// edges (`skeleton_all_pairs_distances` with `edge_broken` as blocked mask).
///
/// **Large parts.** A part with more than `max_nodes_per_part` nodes is not
/// embedded whole. Its graph is cut into *chains* — maximal paths of regular
/// (degree-2) nodes between non-regular nodes (ends and junctions; in a pure
/// cycle the smallest node id plays that role). The landmarks are all
/// non-regular nodes, plus 2 interior nodes of every closed chain and 1 of
/// every chain sharing both ends with another chain (so loops cannot
/// collapse), plus the remaining budget of regular nodes spread over the
/// chains in proportion to their geodesic length and evenly spaced by arc
/// length within each chain. SMACOF embeds the landmarks; every other node is
/// placed by linear interpolation, by arc length, between the two nearest
/// landmarks of its chain. Geodesic MDS embeds chains nearly straight, so this
/// is accurate when the landmarks are dense. The budget is a soft cap: the
/// non-regular nodes and the loop picks are always landmarks, even when they
/// outnumber `max_nodes_per_part`. The landmark selection, the interpolation
/// and the SMACOF run are deterministic.
///
/// **Pose normalization.** Each part is centred at the centroid of its nodes
/// and, with `align_principal_axes`, rotated to its principal axes (x the
/// largest variance; each axis signed so its third moment is >= 0). The
/// orientation is otherwise arbitrary: parts are only defined up to a rotation
/// or reflection each, and their relative placement means nothing (all are
/// centred at the origin). Later tests (rotation distortion of matched node
/// sets, with global flips removed) are invariant to that. A one-node part is
/// at the origin.
///
/// @param skel        skeleton (`positions` and `edges` are read).
/// @param edge_broken #E mask of broken (weak connecting) edges, or empty for none.
/// @param opts        see `SkeletonEmbeddingOptions`.
/// @return positions #N×3, part ids #N, per-part statistics (#parts each).
///         An empty skeleton gives empty arrays and `n_parts == 0`.
/// \throw InvalidInputError for an `edge_broken` of the wrong size, an edge
///        end out of range, a non-finite node position, or invalid options.
SkeletonEmbedding embed_skeleton(const Skeleton& skel, const std::vector<bool>& edge_broken = {},
                                 const SkeletonEmbeddingOptions& opts = {});

}  // namespace symcorr
