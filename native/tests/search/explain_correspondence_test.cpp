#include <gtest/gtest.h>

#include "symcorr/core/exceptions.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "symcorr/pipeline/match.h"
#include "symcorr/search/correspondence_search.h"
#include "symcorr/shapes/procedural.h"
#include "prepared_shapes.h"

using namespace symcorr;

namespace {

const PreparedShape& humanoid() { return test::prepared_humanoid(); }

// The first feature of `kind` (-1 if none).
int first_feature(const PreparedShape& P, NodeKind kind) {
  for (int f = 0; f < P.n_features(); ++f)
    if (P.features[f].kind == kind) return f;
  return -1;
}

// Pairs of the identity correspondence P → Q whose walk through the search fails the spatial test.
int spatial_failures(const PreparedShape& P, const PreparedShape& Q, const SearchOptions& o) {
  std::vector<std::pair<int, int>> identity;
  for (int f = 0; f < P.n_features(); ++f) identity.push_back({f, f});
  int n = 0;
  for (const auto& v : explain_correspondence(P, Q, identity, o))
    n += v.failed_test == static_cast<int>(PruneTest::Spatial);
  return n;
}

}  // namespace

TEST(ExplainCorrespondenceTest, identity_passes_every_test_in_search_order) {
  const PreparedShape& P = humanoid();
  std::vector<std::pair<int, int>> identity;
  for (int f = P.n_features() - 1; f >= 0; --f) identity.push_back({f, f});  // any order
  const auto v = explain_correspondence(P, P, identity);
  ASSERT_EQ(static_cast<int>(v.size()), P.n_features());
  const std::vector<int> order = search_order(P, MatchMode::Thesis);
  for (size_t k = 0; k < v.size(); ++k) {
    EXPECT_EQ(v[k].level, static_cast<int>(k));
    EXPECT_EQ(v[k].source, order[k]);
    EXPECT_EQ(v[k].target, order[k]);
    EXPECT_EQ(v[k].failed_test, -1) << "pair " << v[k].source << " rejected by "
                                    << prune_test_name(static_cast<PruneTest>(v[k].failed_test));
  }
}

TEST(ExplainCorrespondenceTest, a_junction_matched_to_an_end_is_rejected_by_the_kind_test) {
  const PreparedShape& P = humanoid();
  const int junction = first_feature(P, NodeKind::Junction), end = first_feature(P, NodeKind::End);
  ASSERT_GE(junction, 0);
  ASSERT_GE(end, 0);
  const auto v = explain_correspondence(P, P, {{junction, end}, {end, junction}});
  ASSERT_EQ(v.size(), 2u);
  // An out-of-range id and a repeated feature are errors, not silently dropped pairs.
  EXPECT_THROW(explain_correspondence(P, P, {{junction, end}, {-1, 3}}), InvalidInputError);
  EXPECT_THROW(explain_correspondence(P, P, {{junction, end}, {P.n_features(), 0}}), InvalidInputError);
  EXPECT_THROW(explain_correspondence(P, P, {{junction, end}, {junction, 0}}), InvalidInputError);
  for (const auto& x : v) EXPECT_EQ(x.failed_test, static_cast<int>(PruneTest::Kind));
  // With the kind test off the same pairs get past it (and fail a later test or pass).
  SearchOptions o;
  o.enabled[static_cast<int>(PruneTest::Kind)] = false;
  for (const auto& x : explain_correspondence(P, P, {{junction, end}, {end, junction}}, o))
    EXPECT_NE(x.failed_test, static_cast<int>(PruneTest::Kind));
}

TEST(ExplainCorrespondenceTest, trunk_test_is_skipped_between_incomparable_cores) {
  // A copy of the humanoid whose trunk distances are all doubled fails the trunk test somewhere
  // on the identity; when its core share is also made very different and
  // `trunk_core_share_tolerance` is small, the trunk test no longer applies.
  const PreparedShape& P = humanoid();
  PreparedShape Q = P;
  for (double& t : Q.trunk)
    if (std::isfinite(t) && t > 0) t = std::min(1.0, 3.0 * t + 0.5);
  std::vector<std::pair<int, int>> identity;
  for (int f = 0; f < P.n_features(); ++f) identity.push_back({f, f});
  SearchOptions o;
  auto trunk_failures = [&](const SearchOptions& so) {
    int n = 0;
    for (const auto& v : explain_correspondence(P, Q, identity, so))
      n += v.failed_test == static_cast<int>(PruneTest::TrunkDistance);
    return n;
  };
  ASSERT_TRUE(std::isfinite(P.core_share));
  EXPECT_GT(P.core_share, 0.0);
  EXPECT_LT(P.core_share, 1.0);
  EXPECT_GE(trunk_failures(o), 1);
  Q.core_share = 1.2 * P.core_share;  // relative difference 0.18: comparable under the default 0.3
  EXPECT_GE(trunk_failures(o), 1);
  Q.core_share = 3.0 * P.core_share;  // relative difference 1.0
  EXPECT_EQ(trunk_failures(o), 0);
  o.trunk_core_share_tolerance = 2.0;  // the largest relative difference: always applies
  EXPECT_GE(trunk_failures(o), 1);
}

TEST(ExplainCorrespondenceTest, part_consistency_keeps_a_cut_off_feature_out_of_a_connected_match) {
  // Q is P with one end feature cut off by a weak connecter: no path joins it to the other
  // features. On the identity, that end and the features before it in search order are joined on
  // P and not on Q: with `part_consistency` the path-length test rejects the end; without it the
  // missing paths are skipped and every pair passes.
  const PreparedShape& P = humanoid();
  PreparedShape Q = P;
  const std::vector<int> order = search_order(P, MatchMode::Thesis);
  int cut = -1;
  for (int k = static_cast<int>(order.size()) - 1; k >= 2 && cut < 0; --k)
    if (P.features[order[k]].kind == NodeKind::End) cut = order[k];
  ASSERT_GE(cut, 0);
  for (int g = 0; g < Q.n_features(); ++g)
    if (g != cut) Q.path_length(cut, g) = Q.path_length(g, cut) = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, int>> identity;
  for (int f = 0; f < P.n_features(); ++f) identity.push_back({f, f});
  auto verdict = [&](const SearchOptions& so) {
    for (const auto& v : explain_correspondence(P, Q, identity, so))
      if (v.source == cut) return v.failed_test;
    return -2;
  };
  SearchOptions o;
  o.part_consistency = false;
  EXPECT_EQ(verdict(o), -1);
  o.part_consistency = true;
  EXPECT_EQ(verdict(o), static_cast<int>(PruneTest::PathLength));
  // The features before it in search order (joined on both shapes) still pass.
  for (const auto& v : explain_correspondence(P, Q, identity, o)) {
    if (v.source == cut) break;
    EXPECT_EQ(v.failed_test, -1) << "feature " << v.source;
  }
}

TEST(ExplainCorrespondenceTest, spatial_test_is_silent_on_a_folded_embedding) {
  // Q is P with its MDS embedding scrambled (each node moved by a large pseudo-random offset), so
  // the spatial test rejects pairs of the identity. Marked as a folded embedding (normalized
  // stress above `spatial_max_stress`), Q's configuration is not used and nothing fails it.
  const PreparedShape& P = humanoid();
  ASSERT_FALSE(P.embedding.part_normalized_stress.empty());
  for (double s : P.embedding.part_normalized_stress) EXPECT_LT(s, SearchOptions{}.spatial_max_stress);
  PreparedShape Q = P;
  for (int i = 0; i < Q.embedding.positions.rows(); ++i)
    for (int k = 0; k < 3; ++k) Q.embedding.positions(i, k) += 3.0 * std::sin(12.9898 * i + 78.233 * k);
  SearchOptions o;
  EXPECT_GE(spatial_failures(P, Q, o), 1);
  for (double& s : Q.embedding.part_normalized_stress) s = 0.5;
  EXPECT_EQ(spatial_failures(P, Q, o), 0);
  o.spatial_max_stress = 0.0;  // never silent
  EXPECT_GE(spatial_failures(P, Q, o), 1);
}

TEST(ExplainCorrespondenceTest, spatial_test_passes_when_one_frame_cannot_be_inverted) {
  // Q's MDS embedding is scrambled within a plane: every target frame of three reference vectors
  // is singular, so the target -> source map cannot be built and the test passes whatever the
  // source -> target map's distortion (large here).
  const PreparedShape& P = humanoid();
  PreparedShape Q = P;
  for (int i = 0; i < Q.embedding.positions.rows(); ++i) {
    for (int k = 0; k < 2; ++k) Q.embedding.positions(i, k) += 3.0 * std::sin(12.9898 * i + 78.233 * k);
    Q.embedding.positions(i, 2) = 0.0;
  }
  SearchOptions o;
  o.rotation_distortion_tolerance = 0.5;  // strict, so that the source -> target map would fail
  EXPECT_EQ(spatial_failures(P, Q, o), 0);
  // Checking the source -> target map alone, the scramble is seen.
  o.spatial_both_directions = false;
  EXPECT_GE(spatial_failures(P, Q, o), 1);
}

TEST(ExplainCorrespondenceTest, spatial_test_does_not_invert_a_flat_frame) {
  // Q is P with its MDS embedding flattened to 2 % along its first axis: every target frame of
  // three references is nearly flat (like four feet on one ground plane), its inverse map blows up,
  // and the target -> source check rejects pairs of the identity. With `spatial_flat_volume` such a frame
  // is only mapped onto, never inverted, and the identity passes.
  // The quadruped's skeleton spreads in three dimensions (the humanoid's lies nearly in a plane).
  static const PreparedShape P = prepare_shape(make_quadruped(), MatchOptions::for_mode(MatchMode::Thesis).prepare);
  PreparedShape Q = P;
  Q.embedding.positions.col(0) *= 0.02;
  SearchOptions o;
  o.spatial_references = 3;  // the rule applies to three-vector frames
  ASSERT_GT(o.spatial_flat_volume, 0.0);
  EXPECT_EQ(spatial_failures(P, Q, o), 0);
  o.spatial_flat_volume = 0.0;
  EXPECT_GE(spatial_failures(P, Q, o), 1);
  // Electors mode is Au et al.'s test: no flat-frame rule.
  EXPECT_EQ(MatchOptions::for_mode(MatchMode::Electors).search.spatial_flat_volume, 0.0);
}

TEST(ExplainCorrespondenceTest, trunk_test_is_skipped_between_differently_broken_axes) {
  // Q is P with its trunk distances rescaled (the trunk test rejects pairs of the identity) and
  // one more core path: its axis broke in two. Trunk distances are then measured to different
  // cores on the two shapes, and with `trunk_same_core_count` the test no longer applies.
  const PreparedShape& P = humanoid();
  ASSERT_FALSE(P.structure.core_paths.empty());
  PreparedShape Q = P;
  for (double& t : Q.trunk)
    if (std::isfinite(t) && t > 0) t = std::min(1.0, 3.0 * t + 0.5);
  std::vector<std::pair<int, int>> identity;
  for (int f = 0; f < P.n_features(); ++f) identity.push_back({f, f});
  auto trunk_failures = [&](const SearchOptions& so) {
    int n = 0;
    for (const auto& v : explain_correspondence(P, Q, identity, so))
      n += v.failed_test == static_cast<int>(PruneTest::TrunkDistance);
    return n;
  };
  SearchOptions o;
  EXPECT_TRUE(o.trunk_same_core_count);  // the default
  EXPECT_GE(trunk_failures(o), 1);  // same number of core paths: the test applies
  Q.structure.core_paths.push_back({Q.structure.core_paths[0].front()});
  EXPECT_EQ(trunk_failures(o), 0);
  o.trunk_same_core_count = false;
  EXPECT_GE(trunk_failures(o), 1);
}

