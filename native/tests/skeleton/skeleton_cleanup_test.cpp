#include "symcorr/skeleton/skeleton_cleanup.h"

#include <gtest/gtest.h>

#include <array>

#include "skeleton_test_util.h"

using namespace symcorr;

namespace {

// Nodes `p` joined as a trunk 0–1–…–10 with a branch 5–11–12–13–14, plus `extra` edges. Each
// node gets one surface point `offset` away (so every radius is `offset`).
Skeleton trunk_and_branch(const std::vector<Eigen::RowVector3d>& p, const std::vector<std::array<int, 2>>& extra,
                          double offset, TriangleMesh& mesh) {
  Skeleton s;
  s.positions.resize(static_cast<Eigen::Index>(p.size()), 3);
  for (size_t i = 0; i < p.size(); ++i) s.positions.row(static_cast<Eigen::Index>(i)) = p[i];
  for (int i = 0; i < 10; ++i) s.edges.push_back({i, i + 1});
  s.edges.push_back({5, 11});
  for (int i = 11; i < 14; ++i) s.edges.push_back({i, i + 1});
  for (const auto& e : extra) s.edges.push_back({e[0], e[1]});
  mesh.V.resize(s.n_nodes(), 3);
  for (int i = 0; i < s.n_nodes(); ++i) mesh.V.row(i) = s.positions.row(i) + Eigen::RowVector3d(0, 0, offset);
  mesh.F.resize(1, 3);
  mesh.F << 0, 1, 2;
  for (int i = 0; i < s.n_nodes(); ++i) s.vertex_node.push_back(i);
  normalize_skeleton(s);
  update_node_radii(s, mesh);
  return s;
}

// A straight trunk 0..10 along x with a long branch at node 5 and a tiny spur at node 3;
// nodes 7 and 8 are nearly coincident. Surface points 0.3 from their nodes.
Skeleton trunk_with_spur(TriangleMesh& mesh) {
  std::vector<Eigen::RowVector3d> p;
  for (int i = 0; i <= 10; ++i) p.emplace_back(i * 1.0, 0, 0);
  p[8] = Eigen::RowVector3d(7.001, 0, 0);  // near-duplicate of node 7 (9 still at 9)
  for (int i = 1; i <= 4; ++i) p.emplace_back(5, i * 1.0, 0);  // branch nodes 11..14
  p.emplace_back(3, 0.15, 0);                                   // spur node 15
  return trunk_and_branch(p, {{3, 15}}, 0.3, mesh);
}

}  // namespace

TEST(SkeletonCleanupTest, removes_spur_and_merges_duplicates) {
  TriangleMesh mesh;
  Skeleton s = trunk_with_spur(mesh);
  ASSERT_EQ(symcorr::test::count_kind(s, NodeKind::End), 4);
  SkeletonCleanupOptions o;
  o.merge_length_ratio = 0.01;  // × D = 10 -> 0.1
  o.spur_length_ratio = 0.02;   // 0.2
  o.spur_radius_factor = 0.0;
  const CleanupStats st = cleanup_skeleton(s, mesh, 10.0, o);
  EXPECT_EQ(st.removed_spurs, 1);
  EXPECT_GE(st.merged_nodes, 1);
  EXPECT_EQ(symcorr::test::count_kind(s, NodeKind::End), 3);
  EXPECT_EQ(symcorr::test::count_kind(s, NodeKind::Junction), 1);
  // Every vertex still maps to a live node, 
  for (int v : s.vertex_node) EXPECT_TRUE(v >= 0 && v < s.n_nodes());
  // The spur's vertex went to the node it hung from (x = 3 on the trunk).
  EXPECT_LT((s.positions.row(s.vertex_node[15]) - Eigen::RowVector3d(3, 0, 0)).norm(), 1e-9);
}

TEST(SkeletonCleanupTest, long_branches_survive_and_radius_rule_applies) {
  TriangleMesh mesh;
  Skeleton s = trunk_with_spur(mesh);
  SkeletonCleanupOptions o;
  o.merge_length_ratio = 0.0;
  o.spur_length_ratio = 0.0;
  o.spur_radius_factor = 1.5;  // the spur's surface reaches 0.34 from the junction < 1.5 × its radius 0.3
  cleanup_skeleton(s, mesh, 10.0, o);
  EXPECT_EQ(symcorr::test::count_kind(s, NodeKind::End), 3);
  EXPECT_EQ(s.n_nodes(), 15);
}

