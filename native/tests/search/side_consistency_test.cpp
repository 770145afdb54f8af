#include "symcorr/search/side_consistency.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "symcorr/features/limb_bend.h"
#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"
#include "helpers.h"

using namespace symcorr;

namespace {

// Features of a figure: 0 left foot, 1 right foot (bends decide: +0.5 / −0.5), 2 left hand,
// 3 right hand (straight: no bend), 4–6 fingers of the left hand, 7 head. Relations: everything on
// the left is on one side, everything on the right on the other, the head on neither.
PreparedShape figure() {
  PreparedShape s;
  const int F = 8;
  s.features.resize(F);
  s.partner = {1, 0, 3, 2, -1, -1, -1, -1};
  s.limb_bend = {0.5, -0.5, 0, 0, 0, 0, 0, 0};
  const int label[F] = {1, -1, 1, -1, 1, 1, 1, 0};
  s.side_relation.assign(F * F, 0);
  for (int a = 0; a < F; ++a)
    for (int b = 0; b < F; ++b)
      if (a != b) s.side_relation[a * F + b] = static_cast<signed char>(label[a] * label[b]);
  return s;
}

using Pairs = std::vector<std::pair<int, int>>;

}  // namespace

TEST(SideConsistencyTest, the_bends_decide_and_the_relations_carry_their_sides) {
  const PreparedShape P = figure(), Q = figure();
  EXPECT_TRUE(sides_consistent(P, Q, {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {7, 7}}));
  EXPECT_FALSE(sides_consistent(P, Q, {{0, 1}}));                   // a left foot on a right one
  EXPECT_FALSE(sides_consistent(P, Q, {{0, 0}, {2, 3}}));           // the left hand on the right hand
  EXPECT_FALSE(sides_consistent(P, Q, {{1, 1}, {4, 6}, {5, 3}}));   // fingers to the wrong side
  EXPECT_TRUE(sides_consistent(P, Q, {{0, 0}, {7, 7}, {2, 2}}));    // the head says nothing
  // Nothing decided: the hands may go either way (the canonical forms decide those in the search).
  EXPECT_TRUE(sides_consistent(P, Q, {{2, 3}, {3, 2}}));
  EXPECT_TRUE(sides_consistent(P, Q, {{2, 3}, {4, 6}}));
}

TEST(SideConsistencyTest, decided_matches_spread_through_the_relations_and_reversals_are_not_outvoted) {
  const PreparedShape P = figure(), Q = figure();
  // The foot decides; the hand is decided through the foot; the fingers through the hand.
  const Pairs m = {{4, 4}, {2, 2}, {7, 7}, {0, 0}};
  EXPECT_EQ(decided_sides(P, Q, m), (std::vector<char>{1, 1, 0, 1}));
  EXPECT_EQ(decided_sides(P, Q, {{4, 4}, {2, 2}}), (std::vector<char>{0, 0}));
  // R: a target whose left fingers are on its right hand's side. The source's left hand goes to the
  // target's right hand and its fingers to those fingers: three relations keep the hand's match,
  // the two feet reverse it, and the match is inconsistent (no majority).
  PreparedShape R = figure();
  const int F = R.n_features();
  for (int f : {4, 5, 6})
    for (int g = 0; g < F; ++g)
      if (g != f && g != 4 && g != 5 && g != 6 && R.side_relation[f * F + g] != 0)
        R.side_relation[f * F + g] = R.side_relation[g * F + f] = static_cast<signed char>(-R.side_relation[f * F + g]);
  const Pairs wrong_hand = {{0, 0}, {1, 1}, {2, 3}, {4, 4}, {5, 5}, {6, 6}};
  const auto d = decided_sides(P, R, wrong_hand);
  const SideEvidence e = side_evidence(P, R, 2, 3, wrong_hand, d);
  EXPECT_TRUE(e.decided());
  EXPECT_GE(e.same, 3);
  EXPECT_EQ(e.opposite, 2);
  EXPECT_FALSE(e.consistent());
  EXPECT_FALSE(sides_consistent(P, R, wrong_hand));
}

TEST(SideConsistencyTest, missing_tables_say_nothing) {
  PreparedShape P = figure(), Q = figure();
  Q.side_relation.clear();
  Q.limb_bend.clear();
  EXPECT_TRUE(sides_consistent(P, Q, {{0, 1}, {2, 2}, {4, 6}}));
  const SideEvidence e = side_evidence(P, Q, 0, 1, {}, {});
  EXPECT_FALSE(e.decided());
  EXPECT_EQ(P.side(-1, 2), 0);
  EXPECT_EQ(P.side(0, 99), 0);
}

namespace {

// The humanoid with feet, its arms straight and 35° below the horizontal; `arms_up` raises both
// arms above the shoulders instead, bent at the elbows.
TriangleMesh humanoid(bool arms_up) {
  std::vector<Primitive> p = humanoid_primitives();
  for (double side : {1.0, -1.0})
    p.push_back(Primitive::capsule({side * 0.2, 0, 0.07}, {side * 0.21, -0.17, 0.04}, 0.05, 0.035));
  if (arms_up) {
    std::vector<Primitive> q;
    for (const Primitive& x : p)
      if (!(x.type == Primitive::Type::Capsule && x.a.z() > 1.4 && std::abs(x.a.x()) > 0.1)) q.push_back(x);
    for (double side : {1.0, -1.0}) {
      const Eigen::Vector3d shoulder(side * 0.2, 0, 1.45), elbow(side * 0.42, -0.05, 1.62), hand(side * 0.5, -0.1, 1.9);
      q.push_back(Primitive::capsule(shoulder, elbow, 0.055, 0.047));
      q.push_back(Primitive::capsule(elbow, hand, 0.047, 0.04));
    }
    p = q;
  }
  return mesh_from_primitives(p);
}

// Matched paired features whose surface vertices are on opposite sides (x) of the body.
int crossed_pairs(const PreparedShape& P, const PreparedShape& Q, const MatchResult& r, int* paired) {
  int crossed = 0;
  *paired = 0;
  for (const auto& m : r.matches) {
    if (P.partner[m.source] < 0) continue;
    const double xp = P.mesh.V(P.features[m.source].surface_vertex, 0);
    const double xq = Q.mesh.V(Q.features[m.target].surface_vertex, 0);
    if (std::abs(xp) < 0.05 || std::abs(xq) < 0.05) continue;
    ++*paired;
    crossed += (xp > 0) != (xq > 0);
  }
  return crossed;
}

}  // namespace

TEST(SideConsistencyTest, straight_arms_follow_the_feet_in_another_pose_and_in_the_mirror_image) {
  const PreparedShape P = prepare_shape(humanoid(false));
  const PreparedShape posed = prepare_shape(humanoid(true));
  const PreparedShape mirror = prepare_shape(test::mirrored(humanoid(false)));
  // The arms have no bend to go by.
  int straight_arms = 0;
  for (int f = 0; f < P.n_features(); ++f)
    if (P.partner[f] >= 0 && P.mesh.V(P.features[f].surface_vertex, 2) > 1.0 &&
        std::abs(P.limb_bend[f]) < kLimbBendMinChirality)
      ++straight_arms;
  EXPECT_GE(straight_arms, 2);
  for (const PreparedShape* Q : {&posed, &mirror}) {
    const MatchResult r = match_prepared(P, *Q, MatchOptions{});
    int paired = 0;
    EXPECT_EQ(crossed_pairs(P, *Q, r, &paired), 0) << (Q == &posed ? "posed" : "mirror");
    EXPECT_GE(paired, 4) << (Q == &posed ? "posed" : "mirror");  // two feet and two arms
    // Every paired match has its side decided: the arms' by their relations to the feet.
    std::vector<std::pair<int, int>> pairs;
    for (const auto& m : r.matches)
      if (P.partner[m.source] >= 0) pairs.push_back({m.source, m.target});
    const std::vector<char> decided = decided_sides(P, *Q, pairs);
    EXPECT_EQ(std::count(decided.begin(), decided.end(), 1), static_cast<long>(pairs.size()));
  }
}
