#include "symcorr/pipeline/match.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "symcorr/io/match_json.h"
#include "symcorr/shapes/procedural.h"
#include "helpers.h"
#include "prepared_shapes.h"

using namespace symcorr;

namespace {

using test::mirrored;

const PreparedShape& humanoid() { return test::prepared_humanoid(); }

double match_position_error(const PreparedShape& P, const PreparedShape& Q, const MatchResult& r) {
  double worst = 0;
  for (const auto& m : r.matches)
    worst = std::max(worst, (P.mesh.V.row(P.features[m.source].surface_vertex) -
                             Q.mesh.V.row(Q.features[m.target].surface_vertex))
                                .norm());
  return worst;
}

}  // namespace

TEST(MatchTest, identical_shapes_give_the_identity) {
  const PreparedShape& P = humanoid();
  for (MatchMode mode : {MatchMode::Thesis, MatchMode::Electors}) {
    const MatchOptions o = MatchOptions::for_mode(mode);
    const PreparedShape Q = mode == MatchMode::Thesis ? P : prepare_shape(P.mesh, o.prepare);
    const PreparedShape Pm = mode == MatchMode::Thesis ? P : Q;
    const MatchResult r = match_prepared(Pm, Q, o);
    ASSERT_EQ(static_cast<int>(r.matches.size()), Pm.n_features()) << r.reason;
    EXPECT_FALSE(r.search.budget_hit);
    int right = 0;
    for (const auto& m : r.matches) {
      if (mode == MatchMode::Thesis) {
        EXPECT_EQ(m.source, m.target);  // ICD votes and the orientation test leave one solution
      } else {
        // Electors folds mirror images away: itself or its mirror image (x -> -x) is right.
        Eigen::RowVector3d a = Pm.skeleton.positions.row(Pm.features[m.source].node);
        const Eigen::RowVector3d b = Q.skeleton.positions.row(Q.features[m.target].node);
        const double direct = (a - b).norm();
        a[0] = -a[0];
        right += std::min(direct, (a - b).norm()) < 0.05;
      }
    }
    // The baseline's unweighted votes cannot tell hips from shoulders on this humanoid
    // (arms and legs have the same length): it must still get most features right.
    if (mode == MatchMode::Electors) EXPECT_GE(right, static_cast<int>(r.matches.size()) - 2);
  }
}

TEST(MatchTest, orientation_test_rejects_the_mirror_correspondence) {
  // The mirrored humanoid is the same surface with left and right swapped in the
  // vertex order. With the orientation test the matcher must pick the
  // orientation-preserving correspondence: matched points coincide in space.
  // The humanoid has feet pointing forwards: a figure that is symmetric front to back as well
  // (`make_humanoid`, all in one plane) has a rotation that swaps left and right and keeps the
  // orientation, so no orientation cue can tell its sides apart.
  const MatchOptions o = MatchOptions::for_mode(MatchMode::Thesis);
  const PreparedShape P = prepare_shape(make_humanoid_with_feet(), o.prepare);
  const PreparedShape Q = prepare_shape(mirrored(P.mesh), o.prepare);
  const MatchResult r = match_prepared(P, Q, o);
  ASSERT_GE(r.matches.size(), 5u) << r.reason;
  EXPECT_LT(match_position_error(P, Q, r), 0.1);
}

TEST(MatchTest, quadruped_left_right_mirror_keeps_left_and_right) {
  // Left/right mirror of the generated quadruped (y -> -y): with the oriented canonical form the
  // matcher pairs each leg with the leg at the same place, not with its mirror partner.
  const MatchOptions o = MatchOptions::for_mode(MatchMode::Thesis);
  const PreparedShape P = prepare_shape(make_quadruped(), o.prepare);
  TriangleMesh m = P.mesh;
  m.V.col(1) = -m.V.col(1);
  m.F.col(1).swap(m.F.col(2));
  const PreparedShape Q = prepare_shape(m, o.prepare);
  const MatchResult r = match_prepared(P, Q, o);
  ASSERT_GE(r.matches.size(), 6u) << r.reason;
  EXPECT_LT(match_position_error(P, Q, r), 0.1);
}

TEST(MatchTest, shapes_without_common_structure_give_a_valid_result) {
  const MatchOptions o = MatchOptions::for_mode(MatchMode::Thesis);
  const PreparedShape stick = prepare_shape(make_stick(), o.prepare);
  const PreparedShape torus = prepare_shape(make_torus(), o.prepare);
  const MatchResult r = match_prepared(stick, torus, o);
  // Two ends against the torus's single feature: no pair of matches is possible (a candidate
  // needs `min_matches` = 2), so the result is empty and says why.
  ASSERT_EQ(stick.n_features(), 2);
  ASSERT_EQ(torus.n_features(), 1);
  EXPECT_TRUE(r.matches.empty());
  EXPECT_EQ(r.reason, "no candidate correspondence survived the pruning tests");
  const auto j = nlohmann::json::parse(match_to_json(stick, torus, r, "stick", "torus", "thesis"));
  EXPECT_EQ(j["format"], "symcorr.match/1");
  EXPECT_TRUE(j["matches"].is_array());
  EXPECT_EQ(j["source"]["vertex_count"], stick.mesh.n_vertices());
}

TEST(MatchTest, node_budget_stops_the_search_and_is_reported) {
  MatchOptions o = MatchOptions::for_mode(MatchMode::Thesis);
  o.search.max_tree_nodes = 5;
  const PreparedShape& P = humanoid();
  const MatchResult r = match_prepared(P, P, o);
  EXPECT_TRUE(r.search.budget_hit);
  EXPECT_LE(r.search.visited, 5);
  bool reported = false;
  for (const auto& m : r.messages) reported = reported || m.find("budget") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(MatchTest, json_has_the_documented_fields) {
  const PreparedShape& P = humanoid();
  const MatchOptions o = MatchOptions::for_mode(MatchMode::Thesis);
  const MatchResult r = match_prepared(P, P, o);
  const auto j = nlohmann::json::parse(match_to_json(P, P, r, "a.obj", "a.obj", "thesis"));
  for (const char* side : {"source", "target"}) {
    const auto& s = j[side];
    for (const char* k : {"mesh", "vertex_count", "feature_nodes", "symmetry_pairs", "core_nodes", "weak_connecters"})
      EXPECT_TRUE(s.contains(k)) << side << "." << k;
    for (const auto& f : s["feature_nodes"]) {
      EXPECT_TRUE(f["kind"] == "end" || f["kind"] == "junction" || f["kind"] == "regular");
      EXPECT_LT(f["surface_vertex"].get<int>(), P.mesh.n_vertices());
    }
    EXPECT_EQ(s["symmetry_pairs"].size(), 2u);
  }
  EXPECT_EQ(j["matches"].size(), r.matches.size());
  for (const auto& m : j["matches"]) EXPECT_GE(m["score"].get<double>(), 0.0);
  EXPECT_TRUE(j["timings_ms"].contains("search"));
}
