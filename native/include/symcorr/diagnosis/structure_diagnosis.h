#pragma once
/// \file structure_diagnosis.h
/// \brief Structure diagnosis (thesis 3.3): core paths, weak connecters, sub-skeletons.
/// \ingroup diagnosis
///
/// - **Core paths / core nodes**: the symmetry axes and the junctions on them.
/// - **Joint edges** (edges that join separate mesh components, see
///   extract_skeleton) are weak connecters from the start.
/// - **Components scoping**: every node is dominated by its nearest core path
///   (multi-source Dijkstra along the skeleton). An edge between nodes
///   dominated by different core paths is a weak connecter; its end nodes are
///   critical connected nodes and become feature nodes. Only *major* core paths
///   dominate (arc length ≥ `min_scoping_core_share` × the longest): a point
///   axis at a hand (fingers symmetric about the palm) or a short axis of a
///   head is a local symmetry of a part of the figure, not the centre of
///   another object, and must not cut its arm off the body.
/// - **Unity adjusting**: for every symmetric pair (a, b) of junctions/ends,
///   links at `a` with no counterpart at `b` (compared by length) that lead on
///   to another junction are glued-on parts: `a` is a gluing point and the
///   first edge of each such link a weak connecter. Dead-end extra branches (an
///   ear on one side only) and links into dead-end subtrees (one hand's fingers
///   branching differently from the other's) are shape differences and stay
///   connected: a glued-on link closes a loop back to the core.
/// - **Genus reduction**: every cycle through a core node ("core loop") gets a
///   gluing point — the loop's feature node farthest from the core relative to
///   its breadth (distance / radius) — and its thinner loop edge becomes a weak connecter.
/// - **Sub-skeletons**: the connected parts left after removing the weak
///   connecters (used by the search ordering, centricity and the MDS).

#include <array>
#include <vector>

#include "symcorr/skeleton/skeleton.h"
#include "symcorr/symmetry/symmetry_detector.h"

namespace symcorr {

/// Switches and thresholds of the diagnosis.
struct DiagnosisOptions {
  bool components_scoping = true;   ///< weak connecters between the domains of different core paths; default on
  bool unity_adjusting = true;      ///< weak connecters at topology differences of symmetric parts; default on
  bool genus_reduction = true;      ///< break loops through core nodes; default on
  double unity_length_tolerance = 0.35;  ///< links of symmetric junctions match when their lengths differ by less; default 0.35
  /// Components scoping: core paths shorter than this × the longest core path (a single-node
  /// axis has length 0) do not dominate a domain of their own; default 0.25. 0 = every core
  /// path dominates (thesis wording). Why: a short stray axis (a point axis at one hand of a
  /// human) would cut the body into sub-skeletons that another pose of the same shape does not have.
  double min_scoping_core_share = 0.25;
};

/// Result of `diagnose_structure`. Node arrays have #N entries, edge arrays #E.
struct StructureInfo {
  std::vector<std::vector<int>> core_paths;        ///< node sequences (from the symmetry axes)
  std::vector<int> core_nodes;                     ///< junctions on core paths (sorted)
  std::vector<int> core_of;                        ///< #N dominating core path, -1 when there is none
  std::vector<double> trunk_distance;              ///< #N distance to the nearest dominating core node (+inf if none)
  std::vector<bool> weak_edge;                     ///< #E weak connecter flags
  std::vector<std::array<int, 2>> weak_connecters; ///< weak connecters as node pairs
  std::vector<int> critical_nodes;                 ///< critical connected nodes (sorted, unique)
  std::vector<int> gluing_points;                  ///< gluing points (sorted, unique)
  std::vector<int> part;                           ///< #N sub-skeleton id after breaking weak connecters
  int n_parts = 0;                                 ///< number of sub-skeletons
  std::vector<int> promoted;                       ///< nodes that became feature nodes (were regular)
};

/// \brief Diagnose the structure of `skel` from its symmetry (see the file comment).
/// `is_feature` (#N) is updated with promoted nodes.
StructureInfo diagnose_structure(const Skeleton& skel, const SymmetryInfo& symmetry, std::vector<bool>& is_feature,
                                 const DiagnosisOptions& options = {});

/// Connected parts of `skel` when the edges flagged in `blocked` are removed; returns the count.
int skeleton_parts(const Skeleton& skel, const std::vector<bool>& blocked, std::vector<int>& part);

}  // namespace symcorr
