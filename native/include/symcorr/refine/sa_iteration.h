#pragma once
/// \file sa_iteration.h
/// \brief Supplant/attempt ("SA") iteration producing the final correspondence (thesis 3.4.3).
/// \ingroup refine
///
/// Tree paths (voting candidates) are ranked by their total correspondence
/// score Σ V(p, q). The initial correspondence adds paths greedily in that
/// order under the 1-1 rule (a path's pairs that conflict with the current
/// correspondence are skipped) until every source feature is covered; since
/// a partial correspondence rarely covers them all, a path joins only when it
/// brings a new pair and does not lower G (below), and at most
/// `max_iterations` paths are tried. Then, until `max_iterations`: *supplant* the
/// path that contributes least (sum of normalized votes of the pairs it
/// brought), *attempt* the next untried path in rank order in its place; keep
/// the change when the global score rises, else mark the path failed.
///
/// Global score (our choice, the thesis only says "estimated by ICD"):
/// G(C) = Σ_{(p,q)∈C} V̂(p,q) / (1 + ICD(C) / ICD_ref), with V̂ the votes
/// divided by their maximum and ICD_ref the median ICD of the voters: more
/// well-supported pairs raise it, geometric inconsistency lowers it.
/// Electors mode skips the iteration: greedy 1-1 selection by votes.
///
/// An optional filter keeps the merging of paths from building a correspondence that no single
/// path would have passed (the match stage passes `sides_consistent`, search/side_consistency.h):
/// a path joins, and an attempt is kept, only when the correspondence it gives passes the filter.

#include <functional>
#include <utility>
#include <vector>

#include "symcorr/core/progress.h"

#include <Eigen/Core>

#include "symcorr/voting/intersection_configuration.h"
#include "symcorr/voting/weighted_voting.h"

namespace symcorr {

/// Options of the SA iteration.
struct SAOptions {
  int max_iterations = 200;     ///< supplant/attempt rounds; default 200
  double min_vote_share = 0.05; ///< final pairs need at least this share of their row's votes; default 0.05
  /// Work budget: ICD terms of the global scores evaluated (k⁴ for k pairs). A round costs one
  /// global score, so 200 rounds of 58 pairs cost 2·10⁹ terms (2.3 s); the iteration stops at
  /// this budget and says so. Default 3·10⁸.
  long long max_work = 300000000;
  /// Called every 8 rounds with ("sa_iteration", rounds done / max_iterations); an exception it
  /// throws ends the iteration and propagates. Optional.
  ProgressCallback progress;
};

/// \brief Check `options` (rounds in [0, 10⁶], vote share in [0, 1], work budget ≥ 1).
/// \throw InvalidInputError.
void validate_options(const SAOptions& options);

/// The final correspondence.
struct SAResult {
  std::vector<std::pair<int, int>> matches;  ///< (source feature, target feature), sorted by source
  std::vector<double> score;                 ///< per match: vote share V(p,q) / Σ_q' V(p,q')
  double global_score = 0.0;                 ///< G of the result
  double icd = 0.0;                          ///< normalized ICD of the result
  int iterations = 0;                        ///< supplant/attempt rounds done
  int accepted = 0;                          ///< attempts that improved G
  int initial_paths = 0;                     ///< paths in the initial correspondence
  long long work = 0;                        ///< ICD terms of the global scores evaluated
  bool work_budget_hit = false;              ///< stopped by `SAOptions::max_work`
};

/// Accepts or refuses a whole correspondence (pairs sorted by source feature).
using CorrespondenceFilter = std::function<bool(const std::vector<std::pair<int, int>>&)>;

/// \brief SA iteration over the voted candidates (thesis mode). `admissible` (optional) is asked
/// before a path joins the correspondence and before an attempt is kept.
SAResult sa_iteration(const std::vector<Candidate>& candidates, const VotingResult& votes,
                      const IntersectionConfiguration& source_ic, const IntersectionConfiguration& target_ic,
                      const SAOptions& options = {}, const CorrespondenceFilter& admissible = {});

/// \brief Greedy 1-1 selection of the highest votes (electors mode).
SAResult greedy_selection(const VotingResult& votes, const IntersectionConfiguration& source_ic,
                          const IntersectionConfiguration& target_ic, const SAOptions& options = {});

}  // namespace symcorr
