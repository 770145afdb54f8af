// The representative surface vertex of a feature node (features/feature_nodes.h).
#include "symcorr/features/feature_nodes.h"

#include <gtest/gtest.h>

using namespace symcorr;

namespace {

// Path 0–1–2 along x (ends 0 and 2) and a prop node 3 joined to end 2 by a joint edge. Vertices:
// 0 → node 0, 1 → node 1, 2 and 3 → node 2 (vertex 2 next to the node, vertex 3 at the tip).
void end_with_a_joint_edge(Skeleton& s, TriangleMesh& m) {
  s.positions.resize(4, 3);
  s.positions << 0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 1, 0;
  s.edges = {{0, 1}, {1, 2}, {2, 3}};
  s.edge_is_joint = {false, false, true};
  m.V.resize(5, 3);
  m.V << -0.5, 0, 0, 1, 0.3, 0, 2.2, 0.1, 0, 2.6, 0, 0, 2, 1.2, 0;
  s.vertex_node = {0, 1, 2, 2, 3};
  normalize_skeleton(s);
}

}  // namespace

TEST(FeatureSurfaceVertexTest, end_touching_a_prop_takes_its_tip) {
  Skeleton s;
  TriangleMesh m;
  end_with_a_joint_edge(s, m);
  ASSERT_EQ(s.kind[2], NodeKind::End);  // the joint edge does not count as a branch
  EXPECT_EQ(feature_surface_vertex(s, m, 2), 3);  // the tip, not the vertex nearest the node
  EXPECT_EQ(feature_surface_vertex(s, m, 0), 0);
}

TEST(FeatureSurfaceVertexTest, without_the_joint_edge_the_same_tip) {
  Skeleton s;
  TriangleMesh m;
  end_with_a_joint_edge(s, m);
  s.edge_is_joint = {false, false, false};  // now node 2 is a plain path node between 1 and 3
  normalize_skeleton(s);
  ASSERT_EQ(s.kind[2], NodeKind::Regular);
  EXPECT_EQ(feature_surface_vertex(s, m, 2), 2);  // a non-end takes the vertex nearest the node
}
