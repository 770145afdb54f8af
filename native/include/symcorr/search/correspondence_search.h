#pragma once
/// \file correspondence_search.h
/// \brief Combinatorial correspondence search with pruning (thesis 3.4.1).
/// \ingroup search
///
/// A depth-first search over a tree whose level k assigns the k-th source
/// feature node (in the predefined order) to a target feature node or to
/// nothing (partial matching). Each root-to-leaf path is a candidate
/// correspondence. A branch is cut as soon as the new pair fails one of the
/// pruning tests (see `PruneTest`), or when it can no longer reach the best
/// match count found so far minus `null_slack` (branch and bound).
///
/// Ordering: thesis mode orders by sub-skeleton clusters (largest first),
/// junctions before other nodes inside a cluster, central nodes first;
/// electors mode orders all junctions first (Au et al. 2010).

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "symcorr/core/progress.h"
#include "symcorr/prepared/prepared_shape.h"

namespace symcorr {

/// Which method the search follows.
enum class MatchMode {
  Thesis,   ///< symmetry-aware partial correspondence (all tests, structure-aware ordering)
  Electors  ///< baseline of Au et al. 2010: junctions first, no symmetry/structure tests
};

/// The pruning tests, in the order they are applied.
enum class PruneTest : int {
  Kind = 0,          ///< junction ↔ junction, end ↔ end (option `match_kinds`), comparable sub-skeleton shares
  Centricity,        ///< eq. 3.1
  TrunkDistance,     ///< eq. 3.2
  PathLength,        ///< eq. 3.3
  PathRadius,        ///< eq. 3.4
  Topology,          ///< closest junctions must be matched to each other
  Symmetry,          ///< symmetry pair and symmetry core tests
  Spatial,           ///< rotation distortion of the MDS configuration
  Orientation,       ///< handedness of matched triples on the surfaces (beyond the thesis)
  Bound,             ///< branch and bound on the number of matches
  IcdBound,          ///< branch and bound on the ICD: the branch cannot beat the worst kept leaf
  Count
};
constexpr int kPruneTestCount = static_cast<int>(PruneTest::Count);
/// Name of a test for reports ("centricity", ...).
const char* prune_test_name(PruneTest t);

/// Search options. Relative tolerances compare two values a, b as |a − b| / mean(a, b).
struct SearchOptions {
  MatchMode mode = MatchMode::Thesis;        ///< method; default thesis
  bool partial = true;                       ///< allow matching a feature to nothing; default on
  bool match_kinds = true;                   ///< only junction↔junction and end↔end; default on
  double part_share_tolerance = 0.5;         ///< kind test also compares the features' sub-skeleton length shares; default 0.5
  /// ε_C of eq. 3.1; default 0.35. Centricity is normalized by the sub-skeleton's most eccentric
  /// node, a long tail on TOSCA cat0 (legs ≈ 0.73) and a paw on dog0 (legs ≈ 0.97), so a tight
  /// tolerance cuts every true leg pair between such quadrupeds. With the distance-profile vote
  /// factor and `VotingOptions::icd_power` 1.5 the wider test does not let turned families win.
  double centricity_tolerance = 0.35;
  double trunk_tolerance = 0.5;              ///< ε_T of eq. 3.2; default 0.5
  /// The trunk test applies only when the two shapes' core shares (core-path length / skeleton
  /// length) differ by at most this relative difference (2, the largest possible, = always).
  /// Default 0.3: trunk distances are measured to the core, so they compare only between cores of
  /// similar extent (TOSCA cat0's core covers 0.15 of its skeleton, dog0's 0.23).
  double trunk_core_share_tolerance = 0.3;
  /// The trunk test applies only when both shapes have as many core paths (symmetry axes): an
  /// axis broken in two on one shape only (an ant's body) measures trunk distances to other cores,
  /// and the test then rejects true pairs. Default on.
  bool trunk_same_core_count = true;
  double path_length_tolerance = 0.5;        ///< eq. 3.3 (thesis reuses ε_C; separate here); default 0.5
  double path_radius_tolerance = 0.6;        ///< eq. 3.4; default 0.6
  /// Path-length test: two features joined by a path on one shape must be joined by one on the
  /// other. Paths do not cross weak connecters, so this keeps every matched sub-skeleton of one
  /// shape inside one sub-skeleton of the other: the second of two touching figures, cut off by
  /// the weak connecter at their hands, cannot lend a hand to the first. Off: pairs whose path
  /// exists on one side only are skipped (they pass). Default on.
  bool part_consistency = true;
  /// ε_RD, the largest rotation distortion ‖A − R‖_F the spatial test accepts; default 2.5.
  double rotation_distortion_tolerance = 2.5;
  /// Spatial test: reference vectors of the map A (symmetric partner, core node, then the latest
  /// matches, each pair once); 3 = the thesis (A = Y X⁻¹), more = least squares, 0 = every
  /// match in the same sub-skeleton. Default 5 (electors mode: 3). With 3, a frame of three
  /// vectors is often nearly flat (a quadruped's front feet, front junction and a hind foot) and
  /// its inverse map rejects true pairs; two more vectors make the least-squares map well determined.
  int spatial_references = 5;
  /// Spatial test: the distortion of both maps, source → target and target → source, must stay
  /// within ε_RD (default on); off = the source → target map only (the thesis).
  bool spatial_both_directions = true;
  /// Spatial test with 3 references: a frame whose normalized volume |det[x1, x2, x3]| /
  /// (|x1| |x2| |x3|) is below this is nearly flat (four feet on one ground plane) and is not
  /// inverted: only the map from the other frame to it is checked (both flat: the test passes).
  /// 0 = off. Default 0.05: the four feet of a quadruped (TOSCA cat1) are coplanar, and the inverse
  /// map of their frame blows up the distortion.
  double spatial_flat_volume = 0.05;
  /// Spatial test: silent (passes) for features in a sub-skeleton whose MDS embedding has a
  /// normalized stress above this on either shape; 0 = never. Default 0.01. Skeletons with many
  /// long thin branches (8 legs and antennae of an ant, an octopus's arms) cannot be embedded in
  /// R³ without folding branches onto each other, and on a folded embedding the rotation
  /// distortion rejects true pairs.
  double spatial_max_stress = 0.01;
  double orientation_confidence = 0.25;      ///< |n·(g×g)| a triple needs to count in the orientation test; default 0.25
  /// Where the canonical forms say nothing — a shape's form is undecided, or no triple of the pairs
  /// being tested has a confident handedness in both forms — compare the chirality of the limbs'
  /// roots (`PreparedShape::root_handedness`) instead. Default on: an ant's thin legs can leave its
  /// form undecided (SHREC ant 81), and a SHREC human's end triples are all below the confidence;
  /// the test would be silent there and the sides a coin flip. Only as a fallback, because a
  /// torso's limb roots lie nearly in one plane.
  bool orientation_roots_when_undecided = true;
  std::array<bool, kPruneTestCount> enabled{{true, true, true, true, true, true, true, true, true, true, true}};
                                             ///< per-test switch (index = PruneTest)
  long long max_tree_nodes = 300000;         ///< node budget; the search stops and reports when hit
  /// Work budget: ICD table look-ups plus the matched pairs the pair tests compare a candidate pair
  /// with (k(k+1)/2 for a path of k pairs). The node budget does not bound the time when every node
  /// is expensive (a sphere with 30 alike spikes: 300 000 nodes took 12 s, 3·10⁹ ICD terms); this
  /// one does, and unlike a time limit it gives the same result on every machine. The search stops
  /// and reports when it is hit. Default 3·10⁸: 0.7 s at 31 features, 2.9 s at 60 (a larger ICD
  /// table costs more per term); the harness's largest pair (SHREC ant 89 → 91) spends 7.4·10⁷.
  long long max_work = 300000000;
  /// Called every 4096 tree nodes with ("search", fraction of the node or work budget spent,
  /// whichever is larger). An exception it throws ends the search and propagates (the Python
  /// binding raises KeyboardInterrupt this way on Ctrl-C). Optional.
  ProgressCallback progress;
  /// Keep at most this many leaves (lowest ICD first). Default 20 000: a shape with a group of
  /// mutually symmetric parts (the eight legs of an octopus) has thousands of equally good leg
  /// permutations, and in a smaller store the leaves that match every leg fall out.
  int max_candidates = 20000;
  int null_slack = 1;                        ///< branch and bound slack (matches below the best so far)
  int min_matches = 2;                       ///< leaves with fewer matches are dropped
  /// Leaves with fewer matches than this × the longest leaf found so far are dropped before their ICD
  /// is computed: they cannot vote (`VotingOptions::min_length_ratio`; `match_prepared` uses that
  /// value) and would only take places among the `max_candidates` kept. Default 0.7.
  double min_leaf_ratio = 0.7;
};

/// A candidate correspondence (a root-to-leaf path).
struct Candidate {
  std::vector<std::pair<int, int>> matches;  ///< (source feature, target feature)
  double icd = 0.0;                          ///< normalized intersection-configuration distance
};

/// What the search did.
struct SearchStats {
  long long visited = 0;                           ///< tree nodes expanded
  std::array<long long, kPruneTestCount> pruned{}; ///< branches cut by each test
  long long leaves = 0;                            ///< complete paths reached
  long long icd_terms = 0;                         ///< ICD table look-up pairs summed (the search's main cost)
  long long work = 0;                              ///< work units spent (see `SearchOptions::max_work`)
  bool budget_hit = false;                         ///< stopped by `max_tree_nodes` or `max_work`
  bool work_budget_hit = false;                    ///< stopped by `max_work`
  int best_matches = 0;                            ///< largest match count of a leaf
};

/// Result of `correspondence_search`.
struct SearchResult {
  std::vector<Candidate> candidates;  ///< sorted by increasing ICD
  std::vector<int> order;             ///< source features in search order
  SearchStats stats;
};

/// \brief Run the combinatorial search between prepared shapes `P` (source) and `Q` (target).
SearchResult correspondence_search(const PreparedShape& P, const PreparedShape& Q, const SearchOptions& options = {});

/// \brief Check every numeric option of `options` against its valid range (tolerances finite and
/// ≥ 0, budgets positive and bounded); `correspondence_search` calls it first.
/// \throw InvalidInputError naming the option, its range and the value.
void validate_options(const SearchOptions& options);

/// Verdict on one pair of a given correspondence (`explain_correspondence`).
struct PairVerdict {
  int source = -1;        ///< source feature
  int target = -1;        ///< target feature
  int level = -1;         ///< position of `source` in the search order
  int failed_test = -1;   ///< first test that rejects the pair (a `PruneTest` value), -1 if it passes
};

/// \brief Walk the search tree along a given correspondence (pairs in any order): every pair is
/// tested, in search order, against the pairs before it, as the search would test it, and
/// kept afterwards whatever the verdict. A debugging aid: says why a known correspondence is
/// not among the candidates. \throw InvalidInputError for a feature id out of range or used twice.
std::vector<PairVerdict> explain_correspondence(const PreparedShape& P, const PreparedShape& Q,
                                                const std::vector<std::pair<int, int>>& pairs,
                                                const SearchOptions& options = {});

/// Search order of the source features for `mode` (see the file comment).
std::vector<int> search_order(const PreparedShape& P, MatchMode mode);

}  // namespace symcorr
