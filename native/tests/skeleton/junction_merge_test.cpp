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

TEST(JunctionMergeTest, finished_skeletons_of_the_shrec_octopuses_keep_their_junctions_apart) {
  if (!test::has_data()) GTEST_SKIP() << "benchmark data not found at " << test::data_dir();
  const double factor = SkeletonCleanupOptions{}.junction_merge_factor;
  for (const char* id : {"121", "122", "123", "124"}) {
    const TriangleMesh mesh = read_mesh(test::data_dir() + "/shrec07/" + id + ".off");
    const SkeletonResult r = extract_skeleton(mesh);
    EXPECT_EQ(test::count_kind(r.skeleton, NodeKind::End), 8) << id;
    for (double ratio : junction_link_ratios(r.skeleton)) EXPECT_GE(ratio, factor) << id;
  }
}
