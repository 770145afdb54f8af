// Node kinds ignore joint edges: a joint edge links two components' skeletons and
// is not a branch of the shape (docs/skeleton.md, "Several components: joint edges").
#include <gtest/gtest.h>

#include "skeleton_test_util.h"
#include "symcorr/io/skeleton_json.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/extract_skeleton.h"

using namespace symcorr;
using symcorr::test::count_kind;

namespace {

// Two straight 3-node paths 0-1-2 and 3-4-5 along x, joined by `joint`.
Skeleton two_paths(std::array<int, 2> joint) {
  Skeleton s;
  s.positions.resize(6, 3);
  s.positions << 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4, 0, 0, 5, 0, 0;
  s.edges = {{0, 1}, {1, 2}, {3, 4}, {4, 5}, joint};
  s.edge_is_joint = {false, false, false, false, true};
  s.node_component = {0, 0, 0, 1, 1, 1};
  normalize_skeleton(s);
  return s;
}

}  // namespace

TEST(JointEdgeKindsTest, joint_edge_between_ends_keeps_both_ends) {
  const Skeleton s = two_paths({2, 3});
  for (int i : {0, 2, 3, 5}) EXPECT_EQ(s.kind[i], NodeKind::End) << "node " << i;
  for (int i : {1, 4}) EXPECT_EQ(s.kind[i], NodeKind::Regular) << "node " << i;
  EXPECT_EQ(skeleton_degrees(s)[2], 2);          // the graph degree still counts the joint edge
  EXPECT_EQ(skeleton_branch_degrees(s)[2], 1);
}

TEST(JointEdgeKindsTest, joint_edge_on_a_regular_node_does_not_make_a_junction) {
  const Skeleton s = two_paths({1, 4});
  EXPECT_EQ(count_kind(s, NodeKind::Junction), 0);
  EXPECT_EQ(count_kind(s, NodeKind::End), 4);
  EXPECT_EQ(s.kind[1], NodeKind::Regular);
  EXPECT_EQ(s.kind[4], NodeKind::Regular);
}

TEST(JointEdgeKindsTest, json_round_trip_keeps_the_kinds_and_the_stats) {
  const Skeleton s = two_paths({2, 3});
  const std::string text = skeleton_to_json(s);
  EXPECT_NE(text.find("\"ends\": 4"), std::string::npos) << text;
  const Skeleton r = skeleton_from_json(text);
  EXPECT_EQ(r.kind, s.kind);
  EXPECT_EQ(r.edge_is_joint, s.edge_is_joint);
  // Without the joint flag, the same edge is a branch: the two ends become regular.
  Skeleton plain = s;
  plain.edge_is_joint.assign(plain.edges.size(), false);
  update_node_kinds(plain);
  EXPECT_EQ(plain.kind[2], NodeKind::Regular);
  EXPECT_EQ(plain.kind[3], NodeKind::Regular);
}

TEST(JointEdgeKindsTest, two_separate_capsules_keep_two_ends_each) {
  // Two capsules on one line with a gap: the joint edge links their facing tips.
  TriangleMesh a = make_stick(0.8, 0.08);
  TriangleMesh b = make_stick(0.8, 0.08);
  for (int i = 0; i < b.n_vertices(); ++i) b.V(i, 0) += 1.3;
  const TriangleMesh m = merge_meshes({a, b});
  const SkeletonResult r = extract_skeleton(m);
  const Skeleton& s = r.skeleton;
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_EQ(skeleton_component_count(s), 1);
  int joints = 0, joint_edge = -1;
  for (int e = 0; e < s.n_edges(); ++e)
    if (s.edge_is_joint[e]) {
      ++joints;
      joint_edge = e;
    }
  ASSERT_EQ(joints, 1);
  // The joint edge links the facing tips, which stay ends.
  for (int k = 0; k < 2; ++k) EXPECT_EQ(s.kind[s.edges[joint_edge][k]], NodeKind::End);
  int ends[2] = {0, 0};
  for (int i = 0; i < s.n_nodes(); ++i)
    if (s.kind[i] == NodeKind::End) ++ends[s.node_component[i]];
  EXPECT_EQ(ends[0], 2);
  EXPECT_EQ(ends[1], 2);
  EXPECT_EQ(count_kind(s, NodeKind::Junction), 0);
}
