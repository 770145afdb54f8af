// Tests of the skeleton graph geodesics (symcorr/geodesics/skeleton_geodesics.h).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/geodesics/skeleton_geodesics.h"

namespace symcorr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Skeleton make_skeleton(const std::vector<Eigen::RowVector3d>& pos, const std::vector<std::array<int, 2>>& edges) {
  Skeleton s;
  s.positions.resize(static_cast<int>(pos.size()), 3);
  for (size_t i = 0; i < pos.size(); ++i) s.positions.row(static_cast<int>(i)) = pos[i];
  s.radius = Eigen::VectorXd::Ones(static_cast<int>(pos.size()));
  s.edges = edges;
  s.node_component.assign(pos.size(), 0);
  s.edge_is_joint.assign(edges.size(), false);
  update_node_kinds(s);
  return s;
}

/// Y-shaped skeleton with a loop at the end of one arm, a separate 2-node piece
/// and an isolated node. Edge lengths are integers (exact in floating point).
///
///        3                      5 -------- 6
///        |  (2)                 |  (4)  (3)   \ (5)
///        0 ---- 1 -------- 2 ---+-------------'
///       /  (1)      (2)    (edges 2-5, 5-6, 6-2: a 3-4-5 triangle)
///      4 (3, along -z)
///   7 - 8 (1), far away;   9 isolated
Skeleton y_loop_skeleton() {
  return make_skeleton({{0, 0, 0},  {1, 0, 0},     {3, 0, 0},     {0, 2, 0},  {0, 0, -3},
                        {3, 4, 0},  {6, 4, 0},     {10, 10, 10},  {10, 10, 11}, {20, 0, 0}},
                       {{0, 1}, {1, 2}, {0, 3}, {0, 4}, {2, 5}, {5, 6}, {2, 6}, {7, 8}});
}

// Expected all-pairs distances of y_loop_skeleton among nodes 0..6 (hand computed).
const double kExpected[7][7] = {
    // 0  1  2  3  4  5  6
    {0, 1, 3, 2, 3, 7, 8},     // 0
    {1, 0, 2, 3, 4, 6, 7},     // 1
    {3, 2, 0, 5, 6, 4, 5},     // 2
    {2, 3, 5, 0, 5, 9, 10},    // 3
    {3, 4, 6, 5, 0, 10, 11},   // 4
    {7, 6, 4, 9, 10, 0, 3},    // 5
    {8, 7, 5, 10, 11, 3, 0}};  // 6

TEST(SkeletonGeodesicsTest, y_loop_single_source_distances) {
  const Skeleton s = y_loop_skeleton();
  const Eigen::VectorXd d = skeleton_distances(s, 0);
  ASSERT_EQ(d.size(), 10);
  for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(d[j], kExpected[0][j]) << j;
  EXPECT_EQ(d[7], kInf);
  EXPECT_EQ(d[8], kInf);
  EXPECT_EQ(d[9], kInf);
}

TEST(SkeletonGeodesicsTest, all_pairs_distances_match_hand_computed_values) {
  const Skeleton s = y_loop_skeleton();
  const Eigen::MatrixXd D = skeleton_all_pairs_distances(s);
  ASSERT_EQ(D.rows(), 10);
  ASSERT_EQ(D.cols(), 10);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(D(i, j), kExpected[i][j]) << i << "," << j;
  // Disconnected parts: the 7-8 piece and the isolated node 9.
  for (int i = 0; i < 7; ++i)
    for (int j = 7; j < 10; ++j) {
      EXPECT_EQ(D(i, j), kInf);
      EXPECT_EQ(D(j, i), kInf);
    }
  EXPECT_DOUBLE_EQ(D(7, 8), 1.0);
  EXPECT_EQ(D(7, 9), kInf);
  EXPECT_EQ(D(9, 9), 0.0);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) EXPECT_EQ(D(i, j), D(j, i));
}

TEST(SkeletonGeodesicsTest, blocked_edges_are_ignored) {
  const Skeleton s = y_loop_skeleton();
  std::vector<bool> blocked(s.n_edges(), false);
  blocked[6] = true;  // 2-6: node 6 must be reached around the loop via 5
  Eigen::VectorXd d = skeleton_distances(s, 0, blocked);
  EXPECT_DOUBLE_EQ(d[6], 3.0 + 4.0 + 3.0);
  EXPECT_DOUBLE_EQ(d[5], 7.0);

  blocked.assign(s.n_edges(), false);
  blocked[0] = true;  // 0-1: breaks the Y, the arm with the loop is cut off
  d = skeleton_distances(s, 0, blocked);
  EXPECT_DOUBLE_EQ(d[3], 2.0);
  EXPECT_DOUBLE_EQ(d[4], 3.0);
  for (int v : {1, 2, 5, 6}) EXPECT_EQ(d[v], kInf) << v;
  const Eigen::MatrixXd D = skeleton_all_pairs_distances(s, blocked);
  EXPECT_EQ(D(3, 6), kInf);
  EXPECT_DOUBLE_EQ(D(1, 6), 7.0);
  EXPECT_TRUE(skeleton_shortest_path(s, 3, 6, blocked).empty());

  // Blocking nothing explicitly equals the default.
  const std::vector<bool> none(s.n_edges(), false);
  EXPECT_EQ(skeleton_all_pairs_distances(s, none), skeleton_all_pairs_distances(s));
}

TEST(SkeletonGeodesicsTest, shortest_path_node_sequence) {
  const Skeleton s = y_loop_skeleton();
  EXPECT_EQ(skeleton_shortest_path(s, 3, 6), (std::vector<int>{3, 0, 1, 2, 6}));
  EXPECT_EQ(skeleton_shortest_path(s, 6, 4), (std::vector<int>{6, 2, 1, 0, 4}));
  EXPECT_EQ(skeleton_shortest_path(s, 5, 5), (std::vector<int>{5}));
  EXPECT_EQ(skeleton_shortest_path(s, 8, 7), (std::vector<int>{8, 7}));
  EXPECT_TRUE(skeleton_shortest_path(s, 0, 8).empty());
  EXPECT_TRUE(skeleton_shortest_path(s, 9, 0).empty());
  std::vector<bool> blocked(s.n_edges(), false);
  blocked[6] = true;
  EXPECT_EQ(skeleton_shortest_path(s, 3, 6, blocked), (std::vector<int>{3, 0, 1, 2, 5, 6}));

  // The path length equals the distance.
  const auto p = skeleton_shortest_path(s, 4, 5);
  double len = 0.0;
  for (size_t i = 1; i < p.size(); ++i) len += (s.positions.row(p[i]) - s.positions.row(p[i - 1])).norm();
  EXPECT_DOUBLE_EQ(len, kExpected[4][5]);
}

TEST(SkeletonGeodesicsTest, ties_are_broken_deterministically) {
  // Unit square: 0 -> 2 has two paths of length exactly 2 (via 1 or via 3).
  const std::vector<Eigen::RowVector3d> pos = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const Skeleton a = make_skeleton(pos, {{0, 1}, {1, 2}, {2, 3}, {0, 3}});
  const Skeleton b = make_skeleton(pos, {{2, 3}, {0, 3}, {1, 2}, {0, 1}});  // same graph, other edge order
  for (const Skeleton* s : {&a, &b}) {
    EXPECT_EQ(skeleton_shortest_path(*s, 0, 2), (std::vector<int>{0, 1, 2}));  // smallest predecessor wins
    EXPECT_EQ(skeleton_shortest_path(*s, 2, 0), (std::vector<int>{2, 1, 0}));
    EXPECT_EQ(skeleton_shortest_path(*s, 1, 3), (std::vector<int>{1, 0, 3}));
    EXPECT_DOUBLE_EQ(skeleton_distances(*s, 0)[2], 2.0);
  }
}

TEST(SkeletonGeodesicsTest, multi_source_tree) {
  const Skeleton s = y_loop_skeleton();
  const SkeletonPathTree t = skeleton_shortest_path_tree(s, {3, 8, 6, 3});
  EXPECT_DOUBLE_EQ(t.distance[0], 2.0);
  EXPECT_DOUBLE_EQ(t.distance[1], 3.0);
  EXPECT_DOUBLE_EQ(t.distance[2], 5.0);  // tie 3->2 = 5 = 6->2: nearest source picked by smaller predecessor
  EXPECT_DOUBLE_EQ(t.distance[5], 3.0);
  EXPECT_DOUBLE_EQ(t.distance[7], 1.0);
  EXPECT_EQ(t.distance[9], kInf);
  EXPECT_EQ(t.nearest_source[5], 6);
  EXPECT_EQ(t.nearest_source[4], 3);
  EXPECT_EQ(t.nearest_source[7], 8);
  EXPECT_EQ(t.nearest_source[9], -1);
  EXPECT_EQ(t.parent[3], -1);
  EXPECT_EQ(t.parent[4], 0);
  EXPECT_EQ(t.parent_edge[4], 3);
  EXPECT_EQ(t.parent[2], 1);  // predecessors 1 (from 3) and 6 offer 5: node 1 is smaller
  EXPECT_EQ(t.nearest_source[2], 3);
  const Eigen::VectorXd dm = skeleton_distances(s, std::vector<int>{3, 8, 6});
  EXPECT_EQ(dm, t.distance);
  EXPECT_EQ(skeleton_distances(s, std::vector<int>{}).minCoeff(), kInf);
}

TEST(SkeletonGeodesicsTest, invalid_input_throws) {
  const Skeleton s = y_loop_skeleton();
  EXPECT_THROW(skeleton_distances(s, -1), InvalidInputError);
  EXPECT_THROW(skeleton_distances(s, 10), InvalidInputError);
  EXPECT_THROW(skeleton_shortest_path(s, 0, 10), InvalidInputError);
  EXPECT_THROW(skeleton_distances(s, 0, std::vector<bool>(3, false)), InvalidInputError);
  EXPECT_THROW(skeleton_all_pairs_distances(s, std::vector<bool>(s.n_edges() + 1, false)), InvalidInputError);
  Skeleton bad = s;
  bad.edges.push_back({2, 42});
  EXPECT_THROW(skeleton_all_pairs_distances(bad), InvalidInputError);
  bad = s;
  bad.positions(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(skeleton_distances(bad, 0), InvalidInputError);
  // Empty skeleton: all-pairs is 0×0.
  EXPECT_EQ(skeleton_all_pairs_distances(Skeleton{}).size(), 0);
}

}  // namespace
}  // namespace symcorr
