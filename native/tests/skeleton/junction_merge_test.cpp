// The junction merge of the clean-up runs a second time after the vertex-map refinement, with the
// refined radii: no two junctions of a finished skeleton are closer (along the skeleton) than
// `junction_merge_factor` × the larger of their radii.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "helpers.h"
#include "skeleton_test_util.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/extract_skeleton.h"

using namespace symcorr;

namespace {

// Length of every chain of degree-2 nodes that joins two junctions, with the larger radius of the
// two, as (length / radius) ratios.
std::vector<double> junction_link_ratios(const Skeleton& s) {
  const auto adj = skeleton_adjacency(s);
  std::vector<double> out;
  for (int j = 0; j < s.n_nodes(); ++j) {
    if (s.kind[j] != NodeKind::Junction) continue;
    for (int first : adj[j]) {
      int prev = j, cur = first;
      double len = (s.positions.row(cur) - s.positions.row(prev)).norm();
      while (s.kind[cur] == NodeKind::Regular) {
        const int next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
        len += (s.positions.row(next) - s.positions.row(cur)).norm();
        prev = cur;
        cur = next;
      }
      if (s.kind[cur] == NodeKind::Junction && cur > j)
        out.push_back(len / std::max(s.radius[j], s.radius[cur]));
    }
  }
  return out;
}

}  // namespace

TEST(JunctionMergeTest, no_two_junctions_of_a_generated_shape_lie_within_the_merge_distance) {
  const std::vector<std::pair<std::string, TriangleMesh>> shapes = {
      {"octopus", make_octopus(8)}, {"quadruped", make_quadruped()}, {"humanoid", make_humanoid()},
      {"limbed body", make_limbed_body(4)}};
  const double factor = SkeletonCleanupOptions{}.junction_merge_factor;
  for (const auto& [name, mesh] : shapes) {
    const SkeletonResult r = extract_skeleton(mesh);
    EXPECT_GE(test::count_kind(r.skeleton, NodeKind::Junction), 1) << name;
    for (double ratio : junction_link_ratios(r.skeleton)) EXPECT_GE(ratio, factor) << name;
  }
}

TEST(JunctionMergeTest, second_pass_joins_the_split_body_of_shrec_octopus_124) {
  if (!test::has_data()) GTEST_SKIP() << "benchmark data not found at " << test::data_dir();
  const TriangleMesh mesh = read_mesh(test::data_dir() + "/shrec07/124.off");
  SkeletonOptions once;
  once.cleanup.merge_junctions_after_refinement = false;
  const SkeletonResult a = extract_skeleton(mesh, once);
  const SkeletonResult b = extract_skeleton(mesh);
  // The contraction splits the body into two junctions 0.86–0.96 refined radii apart.
  EXPECT_EQ(test::count_kind(a.skeleton, NodeKind::Junction), 2);
  const std::vector<double> ra = junction_link_ratios(a.skeleton);
  ASSERT_EQ(ra.size(), 1u);
  EXPECT_LT(ra[0], 1.0);
  // After the second pass: one junction with all eight legs, the same ends.
  EXPECT_EQ(test::count_kind(b.skeleton, NodeKind::Junction), 1);
  EXPECT_EQ(test::count_kind(b.skeleton, NodeKind::End), test::count_kind(a.skeleton, NodeKind::End));
  EXPECT_EQ(b.cleanup.merged_junctions, a.cleanup.merged_junctions + 1);
  for (double ratio : junction_link_ratios(b.skeleton)) EXPECT_GE(ratio, 1.0);
}
