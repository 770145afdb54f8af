// Every stage's cost is bounded by a deterministic work budget, and hitting one is reported
// (issue 18): the search by `SearchOptions::max_work`, the SA iteration by `SAOptions::max_work`.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "prepared_shapes.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

namespace {

bool has_message(const MatchResult& r, const std::string& part) {
  return std::any_of(r.messages.begin(), r.messages.end(),
                     [&](const std::string& m) { return m.find(part) != std::string::npos; });
}

// The humanoid matched to itself with the defaults: within both budgets.
const MatchResult& unbounded_match() {
  static const MatchResult r = match_prepared(test::prepared_humanoid(), test::prepared_humanoid(), MatchOptions{});
  return r;
}

}  // namespace

TEST(BoundedWorkTest, the_search_stops_at_its_work_budget_and_says_so) {
  const PreparedShape& P = test::prepared_humanoid();
  const MatchResult& full = unbounded_match();
  ASSERT_FALSE(full.search.budget_hit);
  ASSERT_GT(full.search.work, 1000);
  MatchOptions o;
  o.search.max_work = full.search.work / 4;
  const MatchResult cut = match_prepared(P, P, o);
  EXPECT_TRUE(cut.search.work_budget_hit);
  EXPECT_TRUE(cut.search.budget_hit);
  // The budget is checked once per tree node: the overshoot is at most one node's work.
  EXPECT_LT(cut.search.work, o.search.max_work + full.search.work / 10);
  EXPECT_LT(cut.search.visited, full.search.visited);
  EXPECT_TRUE(has_message(cut, "work budget"));
  EXPECT_FALSE(has_message(full, "work budget"));
}

TEST(BoundedWorkTest, the_sa_iteration_stops_at_its_work_budget_and_says_so) {
  const PreparedShape& P = test::prepared_humanoid();
  const MatchResult& full = unbounded_match();
  ASSERT_FALSE(full.sa.work_budget_hit);
  ASSERT_GT(full.sa.work, 0);
  MatchOptions o;
  o.sa.max_work = 1;
  const MatchResult cut = match_prepared(P, P, o);
  EXPECT_TRUE(cut.sa.work_budget_hit);
  EXPECT_LE(cut.sa.iterations, 1);
  EXPECT_FALSE(cut.matches.empty());  // the initial correspondence is still a result
  EXPECT_TRUE(has_message(cut, "SA iteration stopped at its work budget"));
}

TEST(BoundedWorkTest, a_hedgehog_of_alike_spikes_stays_within_both_budgets) {
  ShapeOptions so;
  so.voxel_size = 0.03;
  const MatchOptions o;
  const PreparedShape P = prepare_shape(make_hedgehog(30, so), o.prepare);
  ASSERT_GE(P.n_features(), 25);
  const MatchResult r = match_prepared(P, P, o);
  EXPECT_LE(r.search.work, o.search.max_work + 1000000);
  EXPECT_LE(r.sa.work, o.sa.max_work + 1000000);
  EXPECT_GE(static_cast<int>(r.matches.size()), P.n_features() / 2);
}

TEST(OptionChecksTest, nonsense_options_are_refused_with_the_option_name) {
  const PreparedShape& P = test::prepared_humanoid();
  auto message = [&](auto change) {
    MatchOptions o;
    change(o);
    try {
      match_prepared(P, P, o);
    } catch (const InvalidInputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([](MatchOptions& o) { o.sa.max_iterations = 2000000000; }).find("sa_iterations"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.search.centricity_tolerance = std::nan(""); }).find("centricity_tolerance"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.search.max_tree_nodes = 0; }).find("max_tree_nodes"), std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.voting.icd_power = -1; }).find("icd_power"), std::string::npos);
  EXPECT_EQ(message([](MatchOptions&) {}), "");
  SkeletonOptions s;
  s.mcf.quality_speed_tradeoff = std::nan("");
  EXPECT_THROW(validate_options(s), InvalidInputError);
  s = {};
  s.proxy_target_vertices = -5;
  EXPECT_THROW(validate_options(s), InvalidInputError);
  s = {};
  s.mcf.max_iterations = 0;
  EXPECT_THROW(validate_options(s), InvalidInputError);
  s = {};
  s.cleanup.merge_length_ratio = -1;
  EXPECT_THROW(validate_options(s), InvalidInputError);
  EXPECT_NO_THROW(validate_options(SkeletonOptions{}));
}
