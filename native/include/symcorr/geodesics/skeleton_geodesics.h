#pragma once
/// \file skeleton_geodesics.h
/// \brief Graph geodesics on a curve skeleton: Dijkstra along the skeleton
/// edges, each weighted by its Euclidean length (`skeleton_edge_length`).
/// \ingroup geodesics
///
/// Every function takes an optional `edge_blocked` mask (#E entries, or empty
/// for "no edge blocked"): blocked edges are ignored, which is how later stages
/// evaluate the skeleton with weak connecting edges broken. Unreachable nodes
/// are at +∞.
///
/// **Determinism.** The priority queue orders by (distance, node index), and a
/// node's predecessor is the one that first gave it its final distance; among
/// predecessors offering exactly the same distance the smallest node index
/// wins. Results therefore depend only on the skeleton, never on memory layout.

#include <Eigen/Core>
#include <vector>

#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// Shortest-path tree of a Dijkstra run on a skeleton.
struct SkeletonPathTree {
  Eigen::VectorXd distance;       ///< #N distance from the nearest source (+∞ when unreachable)
  std::vector<int> parent;        ///< #N predecessor node on a shortest path (−1 at sources and unreachable nodes)
  std::vector<int> parent_edge;   ///< #N edge id leading from `parent` (−1 where `parent` is −1)
  std::vector<int> nearest_source;///< #N the source the node's shortest path starts at (−1 when unreachable)
};

/// \brief Dijkstra shortest-path tree from one or several source nodes.
/// @param skel          skeleton (only `positions` and `edges` are read).
/// @param sources       source node ids (duplicates allowed; empty gives all +∞).
/// @param edge_blocked  #E mask of ignored edges, or empty.
/// \throw InvalidInputError for a source or edge end out of [0, #N), an
///        `edge_blocked` of the wrong size, or a non-finite position.
SkeletonPathTree skeleton_shortest_path_tree(const Skeleton& skel, const std::vector<int>& sources,
                                             const std::vector<bool>& edge_blocked = {});

/// \brief Graph distance from `source` to every node.
/// @return #N distances (0 at `source`, +∞ where unreachable).
/// \throw InvalidInputError as `skeleton_shortest_path_tree`.
Eigen::VectorXd skeleton_distances(const Skeleton& skel, int source,
                                   const std::vector<bool>& edge_blocked = {});

/// \brief Graph distance from the nearest of several sources to every node.
/// \throw InvalidInputError as `skeleton_shortest_path_tree`.
Eigen::VectorXd skeleton_distances(const Skeleton& skel, const std::vector<int>& sources,
                                   const std::vector<bool>& edge_blocked = {});

/// \brief All-pairs graph distances.
/// @return #N×#N symmetric matrix, zero diagonal, +∞ between disconnected
///         parts. Exactly symmetric (the smaller of the two directions is kept).
/// \throw InvalidInputError as `skeleton_shortest_path_tree`.
Eigen::MatrixXd skeleton_all_pairs_distances(const Skeleton& skel,
                                             const std::vector<bool>& edge_blocked = {});

/// \brief Node sequence of a shortest path from `a` to `b`.
/// @return nodes a, …, b ({a} when a == b); empty when `b` is unreachable from `a`.
/// \throw InvalidInputError as `skeleton_shortest_path_tree` (also for `b`).
std::vector<int> skeleton_shortest_path(const Skeleton& skel, int a, int b,
                                        const std::vector<bool>& edge_blocked = {});

/// \brief Position of the node at `fraction` of the arc length of the node sequence `path`, from its
/// start: the first node at or beyond that length (fraction 0: the first node, 1: the last).
/// \throw InvalidInputError for an empty path or a node out of range.
Eigen::Vector3d point_along_path(const Skeleton& skel, const std::vector<int>& path, double fraction);

}  // namespace symcorr
