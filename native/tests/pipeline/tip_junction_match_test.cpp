// A hand that ends in two stubby fingers matches a hand that is one end node (tip junctions,
// features/feature_nodes.h), on generated humanoids.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

namespace {

const PreparedShape& prepared(const TriangleMesh& mesh, double tip_stub_factor) {
  static std::map<std::pair<const TriangleMesh*, double>, PreparedShape> cache;
  auto key = std::make_pair(&mesh, tip_stub_factor);
  auto it = cache.find(key);
  if (it == cache.end()) {
    PrepareOptions o = MatchOptions::for_mode(MatchMode::Thesis).prepare;
    o.tip_junctions.stub_factor = tip_stub_factor;
    it = cache.emplace(key, prepare_shape(mesh, o)).first;
  }
  return it->second;
}

const TriangleMesh& stubby() {
  static const TriangleMesh m = make_humanoid_with_stubby_hands(0.065, 0.17);
  return m;
}
const TriangleMesh& plain() {
  static const TriangleMesh m = make_humanoid();
  return m;
}

Eigen::RowVector3d position(const PreparedShape& S, int f) { return S.skeleton.positions.row(S.features[f].node); }

}  // namespace

TEST(TipJunctionMatchTest, stubby_hands_are_tip_junctions_and_match_the_hands_on_their_side) {
  const PreparedShape& A = prepared(stubby(), 1.5);
  const PreparedShape& B = prepared(plain(), 1.5);
  int tips = 0;
  for (int f = 0; f < A.n_features(); ++f)
    if (A.tip_junction[f]) {
      ++tips;
      EXPECT_EQ(A.features[f].kind, NodeKind::Junction);
      EXPECT_GT(std::abs(position(A, f).x()), 0.6);  // at a hand (hands at |x| ≈ 0.71)
    }
  ASSERT_GE(tips, 1);
  const MatchResult r = match_prepared(A, B, MatchOptions::for_mode(MatchMode::Thesis));
  int tip_to_end = 0;
  for (const FeatureMatch& m : r.matches) {
    // Every match keeps its side of the body (left/right = ±x) and its height within 0.2.
    const Eigen::RowVector3d a = position(A, m.source), b = position(B, m.target);
    if (std::abs(a.x()) > 0.1) EXPECT_GT(a.x() * b.x(), 0.0) << m.source << " -> " << m.target;
    EXPECT_LT(std::abs(a.z() - b.z()), 0.2) << m.source << " -> " << m.target;
    tip_to_end += A.tip_junction[m.source] && B.features[m.target].kind == NodeKind::End;
  }
  EXPECT_GE(tip_to_end, 1);
}

TEST(TipJunctionMatchTest, without_the_rule_no_junction_matches_an_end) {
  const PreparedShape& A = prepared(stubby(), 0.0);
  const PreparedShape& B = prepared(plain(), 0.0);
  for (int f = 0; f < A.n_features(); ++f) EXPECT_FALSE(A.tip_junction[f]);
  const MatchResult r = match_prepared(A, B, MatchOptions::for_mode(MatchMode::Thesis));
  ASSERT_FALSE(r.matches.empty());
  for (const FeatureMatch& m : r.matches)
    EXPECT_FALSE(A.features[m.source].kind == NodeKind::Junction && B.features[m.target].kind == NodeKind::End);
}
