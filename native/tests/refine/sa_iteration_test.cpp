// SA iteration (thesis 3.4.3) on candidates that never cover every source feature, as in partial
// matching: the iteration must still run, keep the 1-1 rule and never end below the best path.
#include "symcorr/refine/sa_iteration.h"

#include <gtest/gtest.h>

#include <set>

#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"
#include "prepared_shapes.h"

using namespace symcorr;

namespace {

const PreparedShape& humanoid() { return test::prepared_humanoid(); }

// Identity pairs of the features in `ids`, or pairs shifted by `shift` (mod F) to make wrong ones.
Candidate path(const PreparedShape& P, const std::vector<int>& ids, int shift = 0) {
  Candidate c;
  const int F = P.n_features();
  for (int f : ids) c.matches.push_back({f, (f + shift) % F});
  c.icd = icd_normalized(*P.ic, *P.ic, c.matches);
  return c;
}

}  // namespace

TEST(SAIterationTest, partial_candidates_iterate_and_keep_one_to_one) {
  const PreparedShape& P = humanoid();
  const int F = P.n_features();
  ASSERT_GE(F, 6);
  // Correct paths over the first F-1 features only (feature F-1 is never covered), and wrong ones.
  std::vector<Candidate> cands;
  for (int start = 0; start + 3 <= F - 1; ++start) cands.push_back(path(P, {start, start + 1, start + 2}));
  for (int start = 0; start + 3 <= F - 1; ++start) cands.push_back(path(P, {start, start + 1, start + 2}, 1));
  const VotingResult v = weighted_voting(cands, F, F);
  ASSERT_FALSE(v.electors.empty());
  SAOptions o;
  o.min_vote_share = 0.0;
  const SAResult r = sa_iteration(cands, v, *P.ic, *P.ic, o);
  EXPECT_GT(r.iterations, 0);  // the initial phase does not swallow the whole ranked list
  EXPECT_GE(r.initial_paths, 1);
  std::set<int> sources, targets;
  for (const auto& [p, q] : r.matches) {
    EXPECT_TRUE(sources.insert(p).second);
    EXPECT_TRUE(targets.insert(q).second);
  }
  // Identity paths have ICD 0 and get the larger weights: most of the result is the identity.
  int identity = 0;
  for (const auto& [p, q] : r.matches) identity += p == q;
  EXPECT_GE(identity, static_cast<int>(r.matches.size()) - 1);
  EXPECT_GE(identity, 3);
}

TEST(SAIterationTest, deterministic) {
  const PreparedShape& P = humanoid();
  const int F = P.n_features();
  std::vector<Candidate> cands;
  for (int start = 0; start + 2 <= F; ++start) cands.push_back(path(P, {start, start + 1}, start % 2));
  const VotingResult v = weighted_voting(cands, F, F);
  const SAResult a = sa_iteration(cands, v, *P.ic, *P.ic), b = sa_iteration(cands, v, *P.ic, *P.ic);
  EXPECT_EQ(a.matches, b.matches);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_DOUBLE_EQ(a.global_score, b.global_score);
}
