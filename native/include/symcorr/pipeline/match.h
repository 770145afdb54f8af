#pragma once
/// \file match.h
/// \brief Matching two prepared shapes: search → voting → SA iteration.
/// \ingroup pipeline

#include <string>
#include <vector>

#include "symcorr/pipeline/prepare_shape.h"
#include "symcorr/refine/sa_iteration.h"
#include "symcorr/search/correspondence_search.h"
#include "symcorr/voting/weighted_voting.h"

namespace symcorr {

/// All options of a match. Use `MatchOptions::for_mode` to get consistent defaults.
struct MatchOptions {
  MatchMode mode = MatchMode::Thesis;  ///< thesis or electors
  PrepareOptions prepare;              ///< per-shape preparation (symmetry and diagnosis are off in electors mode)
  SearchOptions search;                ///< search thresholds and switches
  VotingOptions voting;                ///< voting options
  SAOptions sa;                        ///< SA iteration options
  ProgressCallback progress;           ///< optional progress callback

  /// Defaults for `mode`: electors turns off symmetry, diagnosis, weighted votes,
  /// trunk/symmetry/orientation tests, the SA iteration, part consistency and the spatial
  /// test's folded-embedding rule and its five references (the baseline stays Au et al. 2010).
  static MatchOptions for_mode(MatchMode mode);
};

/// One matched feature pair.
struct FeatureMatch {
  int source = -1;      ///< source feature id
  int target = -1;      ///< target feature id
  double score = 0.0;   ///< vote share in [0, 1]
};

/// Result of a match. "No match" is a valid result: `matches` empty and `reason` set.
struct MatchResult {
  std::vector<FeatureMatch> matches;  ///< final correspondence, sorted by source feature
  SearchStats search;                 ///< tree statistics
  int candidates = 0;                 ///< leaves kept
  int electors = 0;                   ///< candidates that voted
  SAResult sa;                        ///< SA details
  StageTimings timings;               ///< per-stage times (ms)
  std::vector<std::string> messages;  ///< notes (budget hit, orientation disabled, ...)
  std::string reason;                 ///< why `matches` is empty, if it is
  /// Triples of matched end features whose handedness (the orientation test's, confident in both
  /// shapes) agrees / disagrees between source and target: the support the surface orientation
  /// gives the result's left/right assignment.
  int orientation_agree = 0;
  int orientation_disagree = 0;
  int root_agree = 0;     ///< the same with the limbs' roots' chirality (`PreparedShape::root_handedness`)
  int root_disagree = 0;  ///< see `root_agree`
  int limb_agree = 0;     ///< matched paired ends whose limb bends (features/limb_bend.h) say the same side
  int limb_disagree = 0;  ///< ... the other side
  /// The result matches both features of a symmetric pair and no more canonical-form triples
  /// support its sides than oppose them: left and right rest on the limbs' roots or on the ICD
  /// alone and may be swapped (a message says so). On the validation half such results hold half
  /// of all left/right flips.
  bool sides_undecided = false;
};

/// \brief Match prepared shapes (source `P`, target `Q`).
MatchResult match_prepared(const PreparedShape& P, const PreparedShape& Q, const MatchOptions& options);

/// \brief Check every numeric option of a match (preparation, search, voting, SA iteration);
/// `match_prepared` and `match_meshes` call it first. \throw InvalidInputError naming the option.
void validate_options(const MatchOptions& options);

/// \brief Prepare both meshes (skeletons optional) and match them.
MatchResult match_meshes(const TriangleMesh& source, const TriangleMesh& target, const MatchOptions& options,
                         PreparedShape* prepared_source = nullptr, PreparedShape* prepared_target = nullptr,
                         const Skeleton* source_skeleton = nullptr, const Skeleton* target_skeleton = nullptr);

}  // namespace symcorr
