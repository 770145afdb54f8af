#include "symcorr/features/side_relation.h"
#include "symcorr/geodesics/skeleton_geodesics.h"
#include "symcorr/core/exceptions.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>

using namespace symcorr;

namespace {

// A stick figure, x to its left, z up: pelvis 0, chest 1, head 2; left leg 3 → knee 4 → foot 5,
// right leg 6 → 7 → 8; left arm 9 → elbow 10 → hand 11 with fingers 12, 13; right arm 14 → 15 →
// hand 16. `left_hand` moves the left hand (and its fingers), e.g. across the body.
struct Figure {
  Skeleton skeleton;
  std::vector<FeatureNode> features;  // feature i is node feature_node[i]
  std::vector<int> partner;
  enum { Pelvis, Chest, Head, LeftFoot, RightFoot, LeftHand, LeftFinger1, LeftFinger2, RightHand };
};

Figure figure(const Eigen::RowVector3d& left_hand = {0.6, 0, 1.0}) {
  Figure f;
  std::vector<Eigen::RowVector3d> x = {
      {0, 0, 1.0},     {0, 0, 1.5},     {0, 0, 1.8},                        // pelvis, chest, head
      {0.1, 0, 0.9},   {0.15, 0, 0.5},  {0.15, 0.1, 0.05},                  // left leg
      {-0.1, 0, 0.9},  {-0.15, 0, 0.5}, {-0.15, 0.1, 0.05},                 // right leg
      {0.2, 0, 1.45},  {0.45, 0, 1.25}, left_hand,                          // left arm
      left_hand + Eigen::RowVector3d(0.02, 0.05, -0.08), left_hand + Eigen::RowVector3d(-0.02, 0.05, -0.08),
      {-0.2, 0, 1.45}, {-0.45, 0, 1.25}, {-0.6, 0, 1.0}};                    // right arm
  Skeleton& s = f.skeleton;
  s.positions.resize(static_cast<Eigen::Index>(x.size()), 3);
  for (size_t i = 0; i < x.size(); ++i) s.positions.row(static_cast<Eigen::Index>(i)) = x[i];
  s.radius = Eigen::VectorXd::Constant(s.n_nodes(), 0.05);
  s.edges = {{0, 1}, {1, 2}, {0, 3}, {3, 4}, {4, 5}, {0, 6}, {6, 7}, {7, 8}, {1, 9},
             {9, 10}, {10, 11}, {11, 12}, {11, 13}, {1, 14}, {14, 15}, {15, 16}};
  update_node_kinds(s);
  for (int node : {0, 1, 2, 5, 8, 11, 12, 13, 16}) f.features.push_back({node, s.kind[node], -1});
  f.partner.assign(f.features.size(), -1);
  f.partner[Figure::LeftFoot] = Figure::RightFoot;
  f.partner[Figure::RightFoot] = Figure::LeftFoot;
  f.partner[Figure::LeftHand] = Figure::RightHand;
  f.partner[Figure::RightHand] = Figure::LeftHand;
  return f;
}

int relation(const std::vector<signed char>& r, int F, int a, int b) { return r[static_cast<size_t>(a) * F + b]; }

}  // namespace

TEST(SideRelationTest, same_side_opposite_side_and_unknown) {
  const Figure f = figure();
  const int F = static_cast<int>(f.features.size());
  const auto r = side_relations(f.skeleton, f.features, f.partner);
  ASSERT_EQ(r.size(), static_cast<size_t>(F * F));
  for (int a = 0; a < F; ++a) {
    EXPECT_EQ(relation(r, F, a, a), 0);
    for (int b = 0; b < F; ++b) EXPECT_EQ(relation(r, F, a, b), relation(r, F, b, a));
  }
  EXPECT_EQ(relation(r, F, Figure::LeftFoot, Figure::RightFoot), -1);      // partners
  EXPECT_EQ(relation(r, F, Figure::LeftHand, Figure::LeftFoot), 1);        // two pairs, lateral directions
  EXPECT_EQ(relation(r, F, Figure::LeftHand, Figure::RightFoot), -1);
  EXPECT_EQ(relation(r, F, Figure::LeftFinger1, Figure::LeftHand), 1);     // nearer the left hand
  EXPECT_EQ(relation(r, F, Figure::LeftFinger1, Figure::RightHand), -1);
  EXPECT_EQ(relation(r, F, Figure::LeftFinger1, Figure::LeftFinger2), 1);  // closed through the hands
  EXPECT_EQ(relation(r, F, Figure::LeftFinger2, Figure::RightFoot), -1);   // ... and the feet
  for (int mid : {Figure::Pelvis, Figure::Chest, Figure::Head})           // on the middle: unknown
    for (int side : {Figure::LeftFoot, Figure::RightHand, Figure::LeftFinger1}) EXPECT_EQ(relation(r, F, mid, side), 0);
}

TEST(SideRelationTest, a_hand_across_the_body_a_rigid_motion_and_the_mirror_image_keep_every_relation) {
  const Figure f = figure();
  const auto r = side_relations(f.skeleton, f.features, f.partner);
  // The left hand reaches over to the right hip: its elbow stays on the left.
  const Figure crossed = figure({-0.25, 0.25, 1.05});
  EXPECT_EQ(side_relations(crossed.skeleton, crossed.features, crossed.partner), r);
  Figure moved = f;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  moved.skeleton.positions = ((f.skeleton.positions * R.transpose()) * 30.0).rowwise() + Eigen::RowVector3d(4, -1, 2);
  EXPECT_EQ(side_relations(moved.skeleton, moved.features, moved.partner), r);
  Figure mirrored = f;
  mirrored.skeleton.positions.col(0) *= -1.0;
  EXPECT_EQ(side_relations(mirrored.skeleton, mirrored.features, mirrored.partner), r);
}

TEST(SideRelationTest, without_pairs_nothing_is_known) {
  const Figure f = figure();
  const auto r = side_relations(f.skeleton, f.features, std::vector<int>(f.features.size(), -1));
  EXPECT_TRUE(std::all_of(r.begin(), r.end(), [](signed char v) { return v == 0; }));
}

TEST(SideRelationTest, closing_follows_the_signs_and_leaves_contradictions_open) {
  const int F = 5;
  auto table = [&](std::initializer_list<std::array<int, 3>> known) {
    std::vector<signed char> r(F * F, 0);
    for (const auto& [a, b, v] : known) r[a * F + b] = r[b * F + a] = static_cast<signed char>(v);
    return r;
  };
  // 0 ~ 1 same side, 1 ~ 2 opposite, 3 ~ 2 same: 0 and 3 are opposite, 1 and 3 too; 4 knows nothing.
  auto r = table({{0, 1, 1}, {1, 2, -1}, {3, 2, 1}});
  close_side_relations(r, F);
  EXPECT_EQ(relation(r, F, 0, 2), -1);
  EXPECT_EQ(relation(r, F, 0, 3), -1);
  EXPECT_EQ(relation(r, F, 1, 3), -1);
  for (int a = 0; a < F; ++a) EXPECT_EQ(relation(r, F, a, 4), 0);
  // 0 ~ 1 ~ 2 same, but 0 ~ 2 opposite: no labelling fits, so 3 (same as 2) stays unknown to 0 and 1.
  auto c = table({{0, 1, 1}, {1, 2, 1}, {0, 2, -1}, {2, 3, 1}});
  const auto known = c;
  close_side_relations(c, F);
  EXPECT_EQ(c, known);
  // A table of the wrong size is left alone.
  std::vector<signed char> odd(7, 1);
  close_side_relations(odd, F);
  EXPECT_EQ(odd, std::vector<signed char>(7, 1));
}

TEST(SideRelationTest, disconnected_partners_give_no_direction) {
  Figure f = figure();
  f.skeleton.edges.erase(f.skeleton.edges.begin() + 5);  // cut the right leg off the pelvis
  const int F = static_cast<int>(f.features.size());
  const auto r = side_relations(f.skeleton, f.features, f.partner);
  EXPECT_EQ(relation(r, F, Figure::LeftFoot, Figure::RightFoot), -1);  // still partners
  const Eigen::MatrixX3d l = lateral_directions(f.skeleton, f.features, f.partner);
  EXPECT_EQ(l.row(Figure::LeftFoot).norm(), 0.0);
  EXPECT_GT(l.row(Figure::LeftHand).norm(), 0.0);
}

TEST(SideRelationTest, points_along_a_path_by_arc_length) {
  const Figure f = figure();
  const std::vector<int> leg = {0, 3, 4, 5};  // pelvis → left foot
  EXPECT_TRUE(point_along_path(f.skeleton, leg, 0.0).isApprox(f.skeleton.positions.row(0).transpose()));
  EXPECT_TRUE(point_along_path(f.skeleton, leg, 1.0).isApprox(f.skeleton.positions.row(5).transpose()));
  // The knee (node 4) is the first node at or beyond half the arc length.
  EXPECT_TRUE(point_along_path(f.skeleton, leg, 0.5).isApprox(f.skeleton.positions.row(4).transpose()));
  EXPECT_THROW(point_along_path(f.skeleton, {}, 0.5), InvalidInputError);
  EXPECT_THROW(point_along_path(f.skeleton, {0, 99}, 0.5), InvalidInputError);
}
