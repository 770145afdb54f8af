// Leaf scoring of the search: every kept candidate carries the ICD of its own matches, and the
// ICD branch and bound (PruneTest::IcdBound) only cuts branches whose leaves could not enter the
// candidate store: the kept candidates are the same with and without it.
#include <gtest/gtest.h>

#include "prepared_shapes.h"
#include "symcorr/search/correspondence_search.h"
#include "symcorr/voting/intersection_configuration.h"

using namespace symcorr;

namespace {

SearchOptions small_store(bool icd_bound) {
  SearchOptions o = MatchOptions::for_mode(MatchMode::Thesis).search;
  o.max_candidates = 8;  // the store fills early, so the bound has a worst kept ICD to compare with
  o.enabled[static_cast<int>(PruneTest::IcdBound)] = icd_bound;
  return o;
}

}  // namespace

TEST(IcdBoundTest, cuts_branches_and_keeps_the_same_candidates) {
  const PreparedShape& P = test::prepared_humanoid();
  const SearchResult with = correspondence_search(P, P, small_store(true));
  const SearchResult without = correspondence_search(P, P, small_store(false));
  ASSERT_FALSE(with.stats.budget_hit);
  ASSERT_FALSE(without.stats.budget_hit);
  EXPECT_GT(with.stats.pruned[static_cast<int>(PruneTest::IcdBound)], 0);
  EXPECT_EQ(without.stats.pruned[static_cast<int>(PruneTest::IcdBound)], 0);
  EXPECT_LT(with.stats.visited, without.stats.visited);
  ASSERT_EQ(with.candidates.size(), without.candidates.size());
  for (size_t i = 0; i < with.candidates.size(); ++i) {
    EXPECT_EQ(with.candidates[i].matches, without.candidates[i].matches) << "candidate " << i;
    EXPECT_DOUBLE_EQ(with.candidates[i].icd, without.candidates[i].icd) << "candidate " << i;
  }
  // The identity (ICD 0) is the best candidate either way.
  ASSERT_FALSE(with.candidates.empty());
  EXPECT_EQ(with.candidates.front().icd, 0.0);
}

TEST(IcdBoundTest, is_silent_until_the_store_is_full) {
  const PreparedShape& P = test::prepared_humanoid();
  SearchOptions o = small_store(true);
  o.max_candidates = 1000000;
  const SearchResult r = correspondence_search(P, P, o);
  EXPECT_EQ(r.stats.pruned[static_cast<int>(PruneTest::IcdBound)], 0);
}

TEST(IcdBoundTest, candidates_carry_the_icd_of_their_matches) {
  // A partial correspondence (different shapes): paths with "nothing" branches between matches,
  // where the search reuses the ICDs of shared prefixes.
  const PreparedShape& P = test::prepared_humanoid();
  static const PreparedShape Q =
      prepare_shape(make_humanoid_with_feet(), MatchOptions::for_mode(MatchMode::Thesis).prepare);
  SearchOptions o = small_store(true);
  o.max_candidates = 200;
  for (const auto* target : {&P, &Q}) {
    const SearchResult r = correspondence_search(P, *target, o);
    ASSERT_FALSE(r.candidates.empty());
    for (const Candidate& c : r.candidates) {
      const double icd = icd_normalized(*P.ic, *target->ic, c.matches);
      EXPECT_NEAR(c.icd, icd, 1e-12 * std::max(1.0, icd));
    }
  }
}
