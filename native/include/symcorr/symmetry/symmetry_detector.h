#pragma once
/// \file symmetry_detector.h
/// \brief Partial intrinsic symmetry on the curve skeleton (thesis 3.2).
/// \ingroup symmetry
///
/// 1. **Junction-span voting.** At every junction j, every pair of its links
///    (x, y) is compared node by node: a ∈ x and b ∈ y are a symmetric pair
///    when their radii agree (Similarity filter) and their arc-length
///    distances to j agree (Distance filter); radii are smoothed over ±2
///    nodes and nodes inside j's own ball are not tested. The Locality filter
///    keeps only the run of symmetric nodes that starts at j and continues
///    without an unmatched stretch longer than `locality_gap_ratio` × the
///    longer link (a 1-D density-based cluster in the spirit of DBSCAN).
///    A link that stops at a junction while its counterpart goes on is
///    extended along its straightest continuation (at most twice), so a part
///    glued onto one side (a hand touching a thigh) does not hide the symmetry. The pair score is the covered fraction of the
///    longer link. A pair scoring at least `pair_threshold` votes its score
///    to every other link of j that is not itself in a symmetric pair: those
///    links are where the symmetry axis runs.
/// 2. **Symmetry axes.** Central links (junction to junction) are taken in
///    decreasing vote order while their vote is at least `axis_threshold`,
///    skipping a link that would make the axes branch or close a cycle. The
///    chains of accepted links are the symmetry axes (the core paths of 3.3).
///    A junction with a symmetric pair that lies on no axis becomes a
///    single-node axis.
/// 3. **Symmetry pairs.** At each axis junction (core node), symmetric link
///    pairs are chosen greedily by score, one partner per link; the far ends
///    of the two links (their first feature nodes away from the axis) become
///    a symmetric pair of feature nodes ("symmetric pair moving"). When both
///    far ends are junctions, their outgoing links are paired recursively.
/// 4. **Group similarity.** Three or more links of one junction connected by
///    symmetric link pairs, each with at least two partners (octopus legs),
///    form a group: their far ends get a group id instead of a single partner.
///
/// Choices where the thesis is vague are documented in docs/symmetry.md.

#include <array>
#include <vector>

#include "symcorr/features/skeleton_links.h"
#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// Thresholds of the symmetry detection (relative values, no units).
struct SymmetryOptions {
  double similarity_tolerance = 0.3;   ///< Similarity filter: max |r_a − r_b| / mean(r); default 0.3
  double distance_tolerance = 0.15;    ///< Distance filter: max |t_a − t_b| / mean(t) (t = arc length to the junction); default 0.15
  double locality_gap_ratio = 0.15;    ///< Locality filter: longest unmatched stretch inside a symmetric cluster, × the longer link; default 0.15
  double pair_threshold = 0.6;         ///< minimum covered fraction of the longer link for a symmetric link pair; default 0.6
  double axis_threshold = 0.5;         ///< minimum vote of a central link to become (part of) an axis; default 0.5
  int max_recursion = 3;               ///< depth of pairing below symmetric junction pairs; default 3
  /// Group similarity: a link joins a group only with two partners scoring at least the
  /// junction's best pair score minus this, or with three partners at all; 1 = every link with
  /// two partners. Default 0.15. Two legs alike at 0.99 and a tail like each of them at 0.67–0.71
  /// are a pair and a tail, not three mutually symmetric parts (a quadruped's hips and shoulders
  /// would otherwise group its legs with the tail or neck and leave it without a leg pair); an
  /// octopus's legs, each with seven partners, stay one group.
  double group_score_margin = 0.15;
  bool axes_avoid_paired_links = true;  ///< links of a junction's strongest symmetric pair never become axis links
                                       ///< (an arm between the hand and the shoulders); default on
};

/// A pair of mutually symmetric links at a junction.
struct SymmetricLinkPair {
  int junction = -1;   ///< skeleton node where both links start
  int link_a = -1;     ///< index into SymmetryInfo::links
  int link_b = -1;     ///< index into SymmetryInfo::links
  double score = 0.0;  ///< covered fraction of the longer link, in [0, 1]
  int end_a = -1;      ///< far end of link_a (after following its straightest continuation through junctions)
  int end_b = -1;      ///< far end of link_b
};

/// Result of `detect_symmetry`. Node-indexed arrays have #N entries.
struct SymmetryInfo {
  std::vector<SkeletonLink> links;            ///< links between feature nodes
  Eigen::VectorXd node_score;                 ///< #N accumulated junction-span votes (for display)
  std::vector<double> link_score;             ///< votes received by each link
  std::vector<SymmetricLinkPair> link_pairs;  ///< every symmetric link pair found by the voting
  std::vector<std::vector<int>> axes;         ///< symmetry axes as node sequences (core paths)
  std::vector<std::array<int, 2>> pairs;      ///< symmetric pairs of (feature) nodes
  std::vector<int> partner;                   ///< #N symmetric partner of a node, -1 if none
  std::vector<int> symmetry_core;             ///< #N core node the node's pair was found from, -1 if none
  std::vector<std::vector<int>> groups;       ///< group similarity: node sets of mutually symmetric parts
  std::vector<int> group_of;                  ///< #N group id, -1 if none
  bool symmetry_found = false;                ///< at least one axis or group

  /// Symmetric partner of node `n` (-1 if none).
  int partner_of(int n) const { return n >= 0 && n < static_cast<int>(partner.size()) ? partner[n] : -1; }
};

/// \brief Detect partial intrinsic symmetry on `skel` (see the file comment).
/// `is_feature` (#N) marks feature nodes (junctions and ends at least).
/// "No symmetry" is a valid result (`symmetry_found == false`), not an error.
SymmetryInfo detect_symmetry(const Skeleton& skel, const std::vector<bool>& is_feature,
                             const SymmetryOptions& options = {});

}  // namespace symcorr
