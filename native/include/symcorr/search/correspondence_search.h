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
  /// ε_C of eq. 3.1; default 0.35 (session 7; 0.25 until then). Centricity is normalized by the
  /// sub-skeleton's most eccentric node, a long tail on TOSCA cat0 (legs ≈ 0.73) and a paw on dog0
  /// (legs ≈ 0.97), so 0.25 cut every true leg pair of cat0 → dog0. With the distance-profile vote
  /// factor and `VotingOptions::icd_power` 1.5 the wider test no longer lets turned families win.
  /// Measured (4 translated copies, mean thesis strict over the categories, ICD power 1): 0.25 →
  /// 0.964, 0.28 → 0.958, 0.30 → 0.964 (quadruped-cross 0.89 → 0.93, recall 0.79 → 0.96; shrec-ant
  /// 0.89 → 0.84); with ICD power 1.5, 0.30 → 0.968 (shrec-ant 0.88). With the final session-7
  /// defaults 0.30, 0.33 and 0.35 give identical harness figures (0.970), and 0.35 also matches the
  /// README demo (CGAL cow → camel; the cow's front legs 0.65 against the camel's 0.91) the right
  /// way round: 7 of 8 matches as expected, against 0 of 5 (turned by 180°) at 0.30.
  double centricity_tolerance = 0.35;
  double trunk_tolerance = 0.5;              ///< ε_T of eq. 3.2; default 0.5
  /// The trunk test applies only when the two shapes' core shares (core-path length / skeleton
  /// length) differ by at most this relative difference (2, the largest possible, = always).
  /// Default 0.3 since session 6: trunk distances are measured to the core, so they compare only
  /// between cores of similar extent (TOSCA cat0's core covers 0.15 of its skeleton, dog0's 0.23).
  /// Harness (4 copies, mean thesis strict over the categories): 2 → 0.932, 0.8 → 0.932,
  /// 0.65 / 0.5 → 0.938, 0.3 → 0.944 (tosca-intra 0.87 → 0.92, quadruped-cross 0.67 → 0.75, no row
  /// worse), 0.15 / 0 → 0.944. (In session 3, before the later tests, 0.3 had been worse: 0.797 vs 0.807.)
  double trunk_core_share_tolerance = 0.3;
  /// The trunk test applies only when both shapes have as many core paths (symmetry axes): an
  /// axis broken in two on one shape only (SHREC ant 84, copy 2: axes {0, 12} and {1, 11} against
  /// one axis on 83) measures trunk distances to other cores, and the test rejected 9 of 11 true
  /// pairs. Default on since session 6: over 4 translated copies shrec-ant 0.65 → 0.77 strict and
  /// human-cross recall 0.87 → 0.94 at the same precision (michael0 pairs gain 3–6 matches), no
  /// pair worse. It makes the ants' trees larger where their orientation test is silent: 81 → 82
  /// copy 2 took 245k nodes / 128 ms before the tighter match-count bound, `IncrementalIcd` and the
  /// limb-root orientation fallback, 31k nodes / 14 ms after; the slowest harness match is now
  /// octopus 121 → 122 (~56k nodes, 63 ms).
  bool trunk_same_core_count = true;
  double path_length_tolerance = 0.5;        ///< eq. 3.3 (thesis reuses ε_C; separate here); default 0.5
  double path_radius_tolerance = 0.6;        ///< eq. 3.4; default 0.6
  /// Path-length test: two features joined by a path on one shape must be joined by one on the
  /// other. Paths do not cross weak connecters, so this keeps every matched sub-skeleton of one
  /// shape inside one sub-skeleton of the other: the second of two touching figures, cut off by
  /// the weak connecter at their hands, cannot lend a hand to the first. Off: pairs whose path
  /// exists on one side only are skipped (they pass). Default on since session 5: over the
  /// harness (2 translated copies) only composite-two changes, from 8 matches with 1 on the
  /// second figure to 7 with none, and its search from the 300 000-node budget (111 ms) to
  /// 24–27k nodes (3 ms).
  bool part_consistency = true;
  /// ε_RD; default 2.5. Measured over 4 translated copies of every harness pair (thesis strict,
  /// mean over categories): 1.5 → 0.704, 2.5 → 0.746 (armadillo 0.50 → 1.00, ant 0.51 → 0.59).
  double rotation_distortion_tolerance = 2.5;
  /// Spatial test: reference vectors of the map A (symmetric partner, core node, then the latest
  /// matches, each pair once); 3 = the thesis (A = Y X⁻¹), more = least squares, 0 = every
  /// match in the same sub-skeleton. Default 5 since session 5 (electors mode: 3). With 3, a
  /// frame of three vectors is often nearly flat (cat1's front feet, front junction and a hind
  /// foot: normalized volume 0.015) and its inverse map rejects true pairs; two more vectors
  /// make the least-squares map well determined. Measured over 4 translated copies (thesis
  /// strict): armadillo 0.90 → 1.00 (recall 0.67 → 0.83), human-cross 0.97 → 0.99, horse0 → horse5,
  /// dog0 → dog1, wolf0 → horse0 and 381 → dog0 up on every copy, wolf0 → wolf1 1.00 → 0.91; the
  /// 180° turn of cat0 stays a coin flip (its pairs right on 2 copies of 4 either way):
  /// tosca-intra 0.88 → 0.87, quadruped-cross 0.71 → 0.67; mean over the categories 0.900 → 0.908.
  /// 6 and 8 give the same as 5 (2 copies).
  int spatial_references = 5;
  /// Spatial test: the symmetric-partner and core vectors are used only when the current partial
  /// correspondence does not contradict them (the two partners/cores matched to each other, or
  /// both unmatched); default false (thesis: always used).
  bool spatial_consistent_references = false;
  /// Spatial test: also skip (pass) when the smallest singular value of the reference vectors is
  /// below this × the largest (nearly coplanar vectors make A ill-conditioned); default 0 (off:
  /// only the thesis's near-singular check). Measured with ε_RD 2.5 over 4 translated copies:
  /// 0.1 lowers the mean strict precision over the categories 0.746 → 0.658; least squares
  /// over all matches (`spatial_references` 0) 0.746 → 0.682.
  double spatial_min_condition = 0.0;
  /// Spatial test: the distortion of both maps, source → target and target → source, must stay
  /// within ε_RD (default on); off = the source → target map only (the thesis). Measured off
  /// (session 5, 2 translated copies): tosca-intra 0.82 → 0.78, quadruped-cross 0.76 → 0.63,
  /// shrec-ant 0.45 → 0.65, armadillo 0.90 → 0.80.
  bool spatial_both_directions = true;
  /// Spatial test with 3 references: a frame whose normalized volume |det[x1, x2, x3]| /
  /// (|x1| |x2| |x3|) is below this is nearly flat (four feet on one ground plane) and is not
  /// inverted: only the map from the other frame to it is checked (both flat: the test passes).
  /// 0 = off. Default 0.05 since session 7. The four feet of TOSCA cat1 are coplanar, so the
  /// inverse map blew up (distortion 1.33 one way, 73.7 the other). Session 5 (2 copies) kept it
  /// off: it let turned or mirrored correspondences through (quadruped-cross 0.76 → 0.64). With
  /// the distance-profile vote factor they no longer win (4 copies, mean thesis strict over the
  /// categories): 0 → 0.969, 0.02 → 0.968, 0.05 → 0.970, 0.1 → 0.970. At 0.05 no row loses
  /// precision, horse0 → horse5 goes 0.92 → 1.00 on copies 2–3 (composite-stick recall 0.92 → 0.99).
  double spatial_flat_volume = 0.05;
  /// Spatial test: silent (passes) for features in a sub-skeleton whose MDS embedding has a
  /// normalized stress above this on either shape; 0 = never. Default 0.01. Skeletons with many
  /// long thin branches (8 legs and antennae of an ant, an octopus's arms) cannot be embedded in
  /// R³ without folding branches onto each other: harness shapes' stress is 0.0146–0.0213 for the
  /// ants and 0.018–0.031 for the octopuses, at most 0.0055 for every other shape. On a folded
  /// embedding the rotation distortion rejects true pairs (ants, 2 translated copies: thesis
  /// strict 0.45 → 0.89 with `SymmetryOptions::axis_pairs_yield`; 6 copies 0.47 → 0.68).
  double spatial_max_stress = 0.01;
  double orientation_confidence = 0.25;      ///< |n·(g×g)| a triple needs to count in the orientation test; default 0.25
  /// Orientation test: ≥ 1 (default) cuts a branch when disagreeing triples outnumber agreeing ones;
  /// a value in [0, 1) cuts it when disagreements exceed that share of the decided triples
  /// (0 = any confident disagreement rejects; meant for reliable handedness, see
  /// `PrepareOptions::orientation_centre_width`).
  double orientation_max_disagreement = 1.0;
  /// Orientation test between shapes of which one has an undecided canonical form (where it is
  /// silent otherwise): compare the chirality of the limbs' roots (`PreparedShape::root_handedness`)
  /// on both shapes instead. Default on since session 6: SHREC ant 81's form is undecided (volume
  /// ratio 0.23), and 81 → 82 copy 2 goes 0.27 → 0.45 strict, no other harness row moves (4
  /// copies). Using the roots on every pair instead: ants 0.77 → 0.89 and tosca-intra 0.87 → 0.90,
  /// but SHREC humans 1.00 → 0.42 and the composites 1.00 → 0.74 / 0.86 (a torso's limb roots lie
  /// nearly in one plane), mean 0.920 → 0.821.
  bool orientation_roots_when_undecided = true;
  std::array<bool, kPruneTestCount> enabled{{true, true, true, true, true, true, true, true, true, true, true}};
                                             ///< per-test switch (index = PruneTest)
  long long max_tree_nodes = 300000;         ///< node budget; the search stops and reports when hit
  /// Keep at most this many leaves (lowest ICD first). Default 20 000 since session 8 (4000 before):
  /// a shape with a group of mutually symmetric parts (the eight legs of an octopus) has thousands of
  /// equally good leg permutations, and with 4000 the leaves that match every leg fell out of the
  /// store (SHREC octopus recall 0.94, electors 0.98). Harness (4 copies, six pairs per SHREC
  /// category): 8000 → octopus recall 0.94, 12 000 → 0.96, 20 000 → 0.98; no other category moves.
  /// Octopus matching mean 30.6 → 37.2 ms, max 45.9 → 61.0 ms.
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
  bool budget_hit = false;                         ///< stopped by `max_tree_nodes`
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
/// not among the candidates. Pairs with out-of-range or repeated features are ignored.
std::vector<PairVerdict> explain_correspondence(const PreparedShape& P, const PreparedShape& Q,
                                                const std::vector<std::pair<int, int>>& pairs,
                                                const SearchOptions& options = {});

/// Search order of the source features for `mode` (see the file comment).
std::vector<int> search_order(const PreparedShape& P, MatchMode mode);

}  // namespace symcorr
