#include "symcorr/pipeline/match.h"

#include "symcorr/features/limb_bend.h"
#include "symcorr/search/side_consistency.h"

#include <algorithm>
#include <cmath>

#include "symcorr/core/option_checks.h"

namespace symcorr {

void validate_options(const MatchOptions& o) {
  validate_options(o.prepare);
  validate_options(o.search);
  validate_options(o.sa);
  check_option("min_length_ratio", o.voting.min_length_ratio, 0, 1);
  check_option("icd_epsilon", o.voting.icd_epsilon, 0, 1e6);
  check_option("profile_scale", o.voting.profile_scale, 0, 1e6);
  check_option("icd_power", o.voting.icd_power, 0, 10);
}

MatchOptions MatchOptions::for_mode(MatchMode mode) {
  MatchOptions o;
  o.mode = mode;
  o.search.mode = mode;
  if (mode == MatchMode::Electors) {
    o.prepare.use_symmetry = false;
    o.prepare.use_diagnosis = false;
    o.voting.weighted = false;
    o.search.enabled[static_cast<int>(PruneTest::TrunkDistance)] = false;
    o.search.enabled[static_cast<int>(PruneTest::Symmetry)] = false;
    o.search.enabled[static_cast<int>(PruneTest::Orientation)] = false;
    // The baseline stays Au et al.'s method: none of symcorr's later additions to the tests.
    o.search.part_consistency = false;
    o.search.spatial_max_stress = 0.0;
    o.search.spatial_flat_volume = 0.0;
    o.search.spatial_references = 3;  // Electors' three previous nodes
  }
  return o;
}

namespace {

// `MatchResult::orientation_agree` / `orientation_disagree` (canonical forms), `root_agree` /
// `root_disagree` (limbs' roots) and `sides_undecided` of `r.matches`.
void count_orientation_support(const PreparedShape& P, const PreparedShape& Q, const SearchOptions& so,
                               MatchResult& r) {
  const bool triples = P.oriented && Q.oriented && !P.handedness.empty() && !Q.handedness.empty();
  std::vector<std::pair<int, int>> ends;
  for (const auto& m : r.matches)
    if (m.source < static_cast<int>(P.orientation_node.size()) && P.orientation_node[m.source] &&
        m.target < static_cast<int>(Q.orientation_node.size()) && Q.orientation_node[m.target])
      ends.push_back({m.source, m.target});
  auto count = [&](bool roots, int& agree, int& disagree) {
    for (size_t i = 0; i < ends.size(); ++i)
      for (size_t j = i + 1; j < ends.size(); ++j)
        for (size_t k = j + 1; k < ends.size(); ++k) {
          const int vote = triple_vote(P, Q, roots, ends[i].first, ends[j].first, ends[k].first, ends[i].second,
                                       ends[j].second, ends[k].second, so.orientation_confidence);
          agree += vote > 0;
          disagree += vote < 0;
        }
  };
  if (triples) count(false, r.orientation_agree, r.orientation_disagree);
  if (triples && !P.root_handedness.empty() && !Q.root_handedness.empty()) count(true, r.root_agree, r.root_disagree);
  std::vector<bool> matched(P.n_features(), false);
  for (const auto& m : r.matches) matched[m.source] = true;
  bool pair_matched = false;
  for (int f = 0; f < P.n_features(); ++f)
    if (matched[f] && f < static_cast<int>(P.partner.size()) && P.partner[f] > f && matched[P.partner[f]])
      pair_matched = true;
  for (const auto& m : r.matches) {
    const double a = m.source < static_cast<int>(P.limb_bend.size()) ? P.limb_bend[m.source] : 0.0;
    const double b = m.target < static_cast<int>(Q.limb_bend.size()) ? Q.limb_bend[m.target] : 0.0;
    if (std::abs(a) < kLimbBendMinChirality || std::abs(b) < kLimbBendMinChirality) continue;
    ((a > 0) == (b > 0) ? r.limb_agree : r.limb_disagree)++;
  }
  // The limbs' bends are the evidence that holds across poses, then the canonical forms; the roots
  // decide where both are silent but are right far less often (docs/engine.md, "Left and right").
  if (!triples && r.limb_agree + r.limb_disagree == 0) return;  // nothing to go by: not flagged (as before)
  r.sides_undecided = pair_matched && (r.limb_agree + r.limb_disagree > 0
                                           ? r.limb_agree <= r.limb_disagree
                                           : r.orientation_agree <= r.orientation_disagree);
  if (r.sides_undecided)
    r.messages.push_back("left and right are uncertain: " + std::to_string(r.limb_agree) + " matched limbs' bends and " +
                         std::to_string(r.orientation_agree) +
                         " triples of matched ends in the surfaces' canonical forms support the sides, " +
                         std::to_string(r.limb_disagree) + " and " + std::to_string(r.orientation_disagree) +
                         " oppose them (limbs' roots: " + std::to_string(r.root_agree) + " / " +
                         std::to_string(r.root_disagree) +
                         "); the sides may be swapped (check a limb before transferring)");
}

}  // namespace

MatchResult match_prepared(const PreparedShape& P, const PreparedShape& Q, const MatchOptions& o) {
  validate_options(o);
  MatchResult r;
  if (!P.oriented || !Q.oriented) r.messages.push_back("orientation test skipped: a surface is not consistently oriented");
  SearchOptions so = o.search;
  if (!so.progress) so.progress = o.progress;
  so.mode = o.mode;
  so.min_leaf_ratio = o.voting.min_length_ratio;  // leaves that could not vote are not kept
  {
    ScopedStageTimer t(r.timings, "search");
    report_progress(o.progress, "search", 0.0);
    SearchResult sr = correspondence_search(P, Q, so);
    r.search = sr.stats;
    r.candidates = static_cast<int>(sr.candidates.size());
    t.stop();
    if (sr.stats.work_budget_hit)
      r.messages.push_back("search stopped at its work budget (" + std::to_string(so.max_work) +
                           " units): the result is the best found so far, not the best there is");
    else if (sr.stats.budget_hit)
      r.messages.push_back("search stopped at its node budget (" + std::to_string(so.max_tree_nodes) +
                           " nodes): the result is the best found so far, not the best there is");
    ScopedStageTimer tv(r.timings, "voting");
    const bool profiles = P.distance_profile.rows() == P.n_features() && Q.distance_profile.rows() == Q.n_features() &&
                          P.distance_profile.cols() == Q.distance_profile.cols() && P.n_features() > 0;
    const Eigen::MatrixXd profile =
        profiles ? profile_dissimilarity(P.distance_profile, Q.distance_profile) : Eigen::MatrixXd();
    const VotingResult v = weighted_voting(sr.candidates, P.n_features(), Q.n_features(), o.voting,
                                           profiles ? &profile : nullptr);
    r.electors = static_cast<int>(v.electors.size());
    tv.stop();
    ScopedStageTimer ts(r.timings, "sa_iteration");
    if (v.electors.empty()) {
      r.reason = sr.candidates.empty() ? "no candidate correspondence survived the pruning tests"
                                       : "no candidate long enough to vote";
      return r;
    }
    SAOptions sa = o.sa;
    if (!sa.progress) sa.progress = o.progress;
    // Merged paths keep the sides each path was tested for (search/side_consistency.h).
    const CorrespondenceFilter same_sides = [&](const std::vector<std::pair<int, int>>& pairs) {
      return sides_consistent(P, Q, pairs);
    };
    r.sa = o.mode == MatchMode::Thesis ? sa_iteration(sr.candidates, v, *P.ic, *Q.ic, sa, same_sides)
                                       : greedy_selection(v, *P.ic, *Q.ic, sa);
    if (r.sa.work_budget_hit)
      r.messages.push_back("SA iteration stopped at its work budget (" + std::to_string(o.sa.max_work) +
                           " ICD terms) after " + std::to_string(r.sa.iterations) + " rounds");
  }
  for (size_t i = 0; i < r.sa.matches.size(); ++i)
    r.matches.push_back({r.sa.matches[i].first, r.sa.matches[i].second, r.sa.score[i]});
  count_orientation_support(P, Q, o.search, r);
  if (r.matches.empty()) r.reason = "the final selection kept no pair";
  report_progress(o.progress, "search", 1.0);
  return r;
}

MatchResult match_meshes(const TriangleMesh& source, const TriangleMesh& target, const MatchOptions& o,
                         PreparedShape* ps, PreparedShape* pt, const Skeleton* ss, const Skeleton* ts) {
  validate_options(o);  // before two preparations, not after them
  StageTimings prep;
  PreparedShape P, Q;
  {
    ScopedStageTimer t(prep, "prepare_source");
    P = prepare_shape(source, o.prepare, ss, "source");
  }
  {
    ScopedStageTimer t(prep, "prepare_target");
    Q = prepare_shape(target, o.prepare, ts, "target");
  }
  MatchResult r = match_prepared(P, Q, o);
  StageTimings all = prep;
  all.merge(r.timings);
  r.timings = all;
  if (ps) *ps = std::move(P);
  if (pt) *pt = std::move(Q);
  return r;
}

}  // namespace symcorr
