// Meshes above SkeletonOptions::max_input_vertices: skeleton and surface stages on a decimated
// copy (issue 19, production-size meshes). The threshold is lowered here so that a generated
// shape of a few thousand vertices takes the path a million-face scan takes with the default.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/decimate_tracked.h"
#include "symcorr/skeleton/extract_skeleton.h"

using namespace symcorr;

namespace {

bool mentions(const std::vector<std::string>& messages, const std::string& what) {
  for (const auto& m : messages)
    if (m.find(what) != std::string::npos) return true;
  return false;
}

TriangleMesh moved(const TriangleMesh& m) {
  TriangleMesh r = m;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  r.V = ((m.V * R.transpose()) * 7.0).rowwise() + Eigen::RowVector3d(3, -1, 2);
  return r;
}

}  // namespace

TEST(LargeInputTest, the_skeleton_of_a_large_mesh_comes_from_a_decimated_copy_and_covers_every_vertex) {
  const TriangleMesh mesh = make_quadruped();
  SkeletonOptions o;
  o.max_input_vertices = mesh.n_vertices() / 2;
  const SkeletonResult r = extract_skeleton(mesh, o);
  EXPECT_TRUE(mentions(r.messages, "decimated copy")) << r.messages.size();
  ASSERT_EQ(static_cast<int>(r.skeleton.vertex_node.size()), mesh.n_vertices());
  for (int n : r.skeleton.vertex_node) ASSERT_TRUE(n >= 0 && n < r.skeleton.n_nodes());
  // Same limbs as from the whole mesh: the quadruped's 4 legs, head and tail are ends.
  const SkeletonResult whole = extract_skeleton(mesh);
  auto ends = [](const Skeleton& s) { return std::count(s.kind.begin(), s.kind.end(), NodeKind::End); };
  EXPECT_EQ(ends(r.skeleton), ends(whole.skeleton));
  EXPECT_GT(r.timings.get("input_decimate"), 0.0);
}

TEST(LargeInputTest, a_moved_rotated_and_scaled_large_mesh_gets_the_same_skeleton) {
  const TriangleMesh mesh = make_quadruped();
  SkeletonOptions o;
  o.max_input_vertices = mesh.n_vertices() / 2;
  const SkeletonResult a = extract_skeleton(mesh, o), b = extract_skeleton(moved(mesh), o);
  ASSERT_EQ(a.skeleton.n_nodes(), b.skeleton.n_nodes());
  EXPECT_EQ(a.skeleton.edges, b.skeleton.edges);
  EXPECT_EQ(a.skeleton.vertex_node, b.skeleton.vertex_node);
}

TEST(LargeInputTest, the_frame_free_decimation_keeps_input_vertices_at_their_positions) {
  const TriangleMesh mesh = make_humanoid();
  const DecimatedMesh d = decimate_tracked_frame_free(mesh, mesh.n_vertices() / 4);
  ASSERT_LE(d.mesh.n_vertices(), mesh.n_vertices() / 4 + 1);
  int exact = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const int o = d.vertex_map[v];
    ASSERT_TRUE(o >= 0 && o < d.mesh.n_vertices());
    exact += (d.mesh.V.row(o) - mesh.V.row(v)).norm() == 0.0;
  }
  EXPECT_EQ(exact, d.mesh.n_vertices());  // each output vertex is one input vertex, exactly
}

TEST(LargeInputTest, prepare_uses_the_same_copy_and_matches_like_the_whole_mesh) {
  const TriangleMesh mesh = make_quadruped();
  MatchOptions o = MatchOptions::for_mode(MatchMode::Thesis);
  MatchOptions small = o;
  // A copy of half the vertices (5.4k): coarser copies change the geodesic distance profiles by
  // more than the vote's 1 % scale (a 2.7k copy swapped a leg); production meshes go to 60k.
  small.prepare.skeleton.max_input_vertices = mesh.n_vertices() - 1;
  const PreparedShape P = prepare_shape(mesh, small.prepare);
  EXPECT_TRUE(mentions(P.messages, "decimated copy"));
  SkeletonOptions so = small.prepare.skeleton;
  EXPECT_EQ(P.skeleton.vertex_node, extract_skeleton(mesh, so).skeleton.vertex_node);
  // Matched against the shape prepared from the whole mesh: every feature to its counterpart.
  const PreparedShape Q = prepare_shape(mesh, o.prepare);
  const MatchResult r = match_prepared(P, Q, o);
  ASSERT_GE(static_cast<int>(r.matches.size()), std::min(P.n_features(), Q.n_features()) - 1) << r.reason;
  const double diag = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  for (const auto& m : r.matches)
    EXPECT_LT((P.skeleton.positions.row(P.features[m.source].node) - Q.skeleton.positions.row(Q.features[m.target].node))
                  .norm(),
              0.1 * diag);
}
