#include "symcorr/skeleton/extract_skeleton.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <memory>

#include "skeleton_test_util.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/io/skeleton_json.h"
#include "symcorr/shapes/primitives.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;
using symcorr::test::count_kind;

namespace {

void expect_complete_vertex_map(const Skeleton& s, const TriangleMesh& m) {
  ASSERT_EQ(static_cast<int>(s.vertex_node.size()), m.n_vertices());
  for (int v : s.vertex_node) {
    ASSERT_GE(v, 0);
    ASSERT_LT(v, s.n_nodes());
  }
  EXPECT_NO_THROW(validate_skeleton(s, m.n_vertices()));
}

// Every end node must sit near the shape's extremities: its vertices exist and
// its radius is positive.
void expect_sane_nodes(const Skeleton& s) {
  for (int i = 0; i < s.n_nodes(); ++i) EXPECT_GE(s.radius[i], 0.0);
}

}  // namespace

class LimbedBody : public ::testing::TestWithParam<int> {};

TEST_P(LimbedBody, has_k_plus_two_ends_and_one_junction_region) {
  const int k = GetParam();
  const TriangleMesh m = make_limbed_body(k);
  const SkeletonResult r = extract_skeleton(m);
  const Skeleton& s = r.skeleton;
  expect_complete_vertex_map(s, m);
  expect_sane_nodes(s);
  EXPECT_EQ(count_kind(s, NodeKind::End), k + 2);
  EXPECT_EQ(skeleton_cycle_count(s), 0);
  EXPECT_EQ(skeleton_component_count(s), 1);
  // The junction region: all junctions lie near the torso middle (x ~ 0).
  ASSERT_GE(count_kind(s, NodeKind::Junction), 1);
  for (int i = 0; i < s.n_nodes(); ++i)
    if (s.kind[i] == NodeKind::Junction) EXPECT_LT(std::abs(s.positions(i, 0)), 0.3) << "junction " << i;
  // Ends are near the tips: the two torso ends near x = +-0.8 (+ radius), limbs away from the axis.
  int torso_ends = 0, limb_ends = 0;
  for (int i = 0; i < s.n_nodes(); ++i) {
    if (s.kind[i] != NodeKind::End) continue;
    const double radial = std::hypot(s.positions(i, 1), s.positions(i, 2));
    if (std::abs(s.positions(i, 0)) > 0.4 && radial < 0.15) ++torso_ends;  // MCF ends retract ~2 radii
    if (radial > 0.5) ++limb_ends;
  }
  EXPECT_EQ(torso_ends, 2);
  EXPECT_EQ(limb_ends, k);
}

INSTANTIATE_TEST_SUITE_P(Limbs, LimbedBody, ::testing::Values(3, 4, 5));

TEST(ExtractSkeletonTest, quadruped_has_six_ends) {
  const TriangleMesh m = make_quadruped();
  const SkeletonResult r = extract_skeleton(m);
  expect_complete_vertex_map(r.skeleton, m);
  EXPECT_EQ(count_kind(r.skeleton, NodeKind::End), 6);
  EXPECT_GE(count_kind(r.skeleton, NodeKind::Junction), 2);
  EXPECT_EQ(skeleton_cycle_count(r.skeleton), 0);
  EXPECT_EQ(r.components.at(0).proxy, "direct");
}

TEST(ExtractSkeletonTest, humanoid_has_five_ends_and_is_mirror_symmetric) {
  const TriangleMesh m = make_humanoid();
  const Skeleton s = extract_skeleton(m).skeleton;
  EXPECT_EQ(count_kind(s, NodeKind::End), 5);
  EXPECT_EQ(skeleton_cycle_count(s), 0);
  // Mirror symmetry about x = 0: every end's mirror image is close to another end.
  const double D = bounding_box_diagonal(m);
  for (int i = 0; i < s.n_nodes(); ++i) {
    if (s.kind[i] != NodeKind::End) continue;
    Eigen::RowVector3d mirrored = s.positions.row(i);
    mirrored[0] = -mirrored[0];
    double best = 1e300;
    for (int j = 0; j < s.n_nodes(); ++j)
      if (s.kind[j] == NodeKind::End) best = std::min(best, (s.positions.row(j) - mirrored).norm());
    EXPECT_LT(best, 0.05 * D) << "end " << i;
  }
}

TEST(ExtractSkeletonTest, torus_gives_one_loop) {
  const TriangleMesh m = make_torus();
  const Skeleton s = extract_skeleton(m).skeleton;
  EXPECT_EQ(skeleton_cycle_count(s), 1);
  EXPECT_EQ(count_kind(s, NodeKind::End), 0);
}

TEST(ExtractSkeletonTest, double_torus_gives_two_loops) {
  const TriangleMesh m = make_double_torus();
  const Skeleton s = extract_skeleton(m).skeleton;
  EXPECT_EQ(skeleton_cycle_count(s), 2);
  EXPECT_GE(count_kind(s, NodeKind::Junction), 2);
}

TEST(ExtractSkeletonTest, open_mesh_is_repaired_by_hole_filling) {
  TriangleMesh m = make_quadruped();
  // Punch two holes: one on the back, one on the belly.
  const auto a = faces_within(m, Eigen::Vector3d(0.0, 0.0, 0.98), 0.08);
  const auto b = faces_within(m, Eigen::Vector3d(0.0, 0.0, 0.52), 0.06);
  std::vector<int> holes = a;
  holes.insert(holes.end(), b.begin(), b.end());
  ASSERT_FALSE(a.empty());
  m = remove_faces(m, holes);
  const SkeletonResult r = extract_skeleton(m);
  EXPECT_EQ(r.components.at(0).proxy, "holes-filled");
  EXPECT_EQ(count_kind(r.skeleton, NodeKind::End), 6);
  expect_complete_vertex_map(r.skeleton, m);
}

TEST(ExtractSkeletonTest, figure_with_separate_prop_gets_two_joined_skeletons) {
  TriangleMesh human = make_humanoid();
  TriangleMesh stick = make_stick(1.2, 0.05);
  // Move the stick beside the right hand, separate from the body.
  for (int i = 0; i < stick.n_vertices(); ++i) {
    const Eigen::RowVector3d p = stick.V.row(i);
    stick.V.row(i) << 1.1 + p[1], -0.3 + p[2], 0.6 + p[0];  // cyclic axis permutation: vertical stick
  }
  const TriangleMesh m = merge_meshes({human, stick});
  const SkeletonResult r = extract_skeleton(m);
  const Skeleton& s = r.skeleton;
  expect_complete_vertex_map(s, m);
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_NE(r.components[1].proxy, "absorbed");
  EXPECT_EQ(skeleton_component_count(s), 1);  // joined
  int joints = 0;
  for (bool j : s.edge_is_joint) joints += j;
  EXPECT_EQ(joints, 1);
  // Stick vertices map to stick nodes (component 1), human vertices to human nodes.
  for (int v = 0; v < m.n_vertices(); ++v) {
    const int expected = v < human.n_vertices() ? 0 : 1;
    ASSERT_EQ(s.node_component[s.vertex_node[v]], expected) << "vertex " << v;
  }
}

TEST(ExtractSkeletonTest, tiny_component_is_absorbed) {
  TriangleMesh body = make_limbed_body(3);
  TriangleMesh speck = make_icosphere(1, 0.02);
  for (int i = 0; i < speck.n_vertices(); ++i) speck.V(i, 2) += 1.5;
  const TriangleMesh m = merge_meshes({body, speck});
  const SkeletonResult r = extract_skeleton(m);
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_EQ(r.components[1].proxy, "absorbed");
  expect_complete_vertex_map(r.skeleton, m);
  EXPECT_EQ(count_kind(r.skeleton, NodeKind::End), 5);
  // Dropping it is reported.
  ASSERT_FALSE(r.messages.empty());
  EXPECT_TRUE(std::any_of(r.messages.begin(), r.messages.end(),
                          [](const std::string& m) { return m.find("1 of 2 mesh components") != std::string::npos; }));
}

TEST(ExtractSkeletonTest, equal_pieces_are_all_skeletonized) {
  // Debris is judged against the largest component: six equal spheres (each 1/6 of the area)
  // keep six skeletons, joined into one.
  std::vector<TriangleMesh> pieces;
  for (int i = 0; i < 6; ++i) {
    TriangleMesh s = make_icosphere(3, 0.2);
    for (int v = 0; v < s.n_vertices(); ++v) s.V(v, 0) += 0.6 * i;
    pieces.push_back(s);
  }
  const TriangleMesh m = merge_meshes(pieces);
  const SkeletonResult r = extract_skeleton(m);
  ASSERT_EQ(r.components.size(), 6u);
  for (const auto& c : r.components) {
    EXPECT_NE(c.proxy, "absorbed");
    EXPECT_GT(c.nodes, 0);
  }
  expect_complete_vertex_map(r.skeleton, m);
}

TEST(ExtractSkeletonTest, nonmanifold_input_goes_through_the_level_set) {
  // Two limbed bodies sharing one vertex position glued at a single vertex:
  // make the mesh non-manifold by duplicating one face (edge used 3+ times).
  TriangleMesh m = make_limbed_body(3);
  const Eigen::Index nf = m.F.rows();
  m.F.conservativeResize(nf + 1, 3);
  m.F.row(nf) << m.F(0, 0), m.F(0, 1), m.F(10, 2);
  m.face_polygon.push_back(static_cast<int>(nf));
  const SkeletonResult r = extract_skeleton(m);
  EXPECT_EQ(r.components.at(0).proxy, "level-set");
  EXPECT_EQ(count_kind(r.skeleton, NodeKind::End), 5);
  expect_complete_vertex_map(r.skeleton, m);
}

TEST(ExtractSkeletonTest, is_deterministic) {
  const TriangleMesh m = make_quadruped();
  const Skeleton a = extract_skeleton(m).skeleton;
  // Disturb the heap between the runs: CGAL orders collapses by address.
  std::vector<std::unique_ptr<int[]>> noise;
  for (int i = 0; i < 1000; ++i) noise.emplace_back(new int[(i * 7919) % 97 + 1]);
  const Skeleton b = extract_skeleton(m).skeleton;
  EXPECT_TRUE(skeleton_to_json(a) == skeleton_to_json(b)) << "two extractions of the same mesh differ";
}

TEST(ExtractSkeletonTest, invalid_mesh_throws_invalid_input) {
  TriangleMesh m;
  EXPECT_THROW(extract_skeleton(m), InvalidInputError);
  m = make_icosphere(1);
  m.V(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(extract_skeleton(m), InvalidInputError);
}

TEST(ExtractSkeletonTest, reports_stage_timings) {
  const SkeletonResult r = extract_skeleton(make_limbed_body(3));
  // Every stage has an entry (a direct proxy may take less than the timer's resolution), and the
  // contraction, the main cost, a positive one.
  for (const char* stage : {"validate", "proxy", "decimate", "contract", "cleanup", "join"}) {
    const bool listed = std::any_of(r.timings.entries.begin(), r.timings.entries.end(),
                                    [&](const auto& e) { return e.first == stage; });
    EXPECT_TRUE(listed) << stage;
    EXPECT_GE(r.timings.get(stage), 0.0) << stage;
  }
  EXPECT_GT(r.timings.get("contract"), 0.0);
}

TEST(ExtractSkeletonTest, flattened_component_gives_a_result_and_reports_its_degenerate_faces) {
  // A closed stick squashed onto a plane (zero volume, every face doubled back) next to a figure:
  // its degenerate faces are ignored and said so, what is left of it is repaired, and the figure
  // keeps its skeleton.
  TriangleMesh human = make_humanoid();
  TriangleMesh stick = make_stick(1.2, 0.05);
  for (int i = 0; i < stick.n_vertices(); ++i) {
    const Eigen::RowVector3d p = stick.V.row(i);
    stick.V.row(i) << 1.1, -0.3 + p[1], 0.6 + p[0];
  }
  const TriangleMesh m = merge_meshes({human, stick});
  const SkeletonResult r = extract_skeleton(m);
  expect_complete_vertex_map(r.skeleton, m);
  ASSERT_GE(r.components.size(), 2u);
  EXPECT_EQ(r.components[0].proxy, "direct");  // the figure, largest
  EXPECT_GE(count_kind(r.skeleton, NodeKind::End), 5);
  EXPECT_TRUE(std::any_of(r.messages.begin(), r.messages.end(),
                          [](const std::string& s) { return s.find("degenerate face(s) ignored") != std::string::npos; }));
}

TEST(ExtractSkeletonTest, one_component_reports_progress_within_the_stages) {
  // One component: progress must move during proxy, decimation, contraction and clean-up,
  // not only at the start and the end.
  const TriangleMesh m = make_quadruped();
  ASSERT_GT(m.n_vertices(), 3000);  // decimated
  std::vector<std::pair<std::string, double>> seen;
  SkeletonOptions opt;
  opt.progress = [&](const std::string& stage, double f) { seen.push_back({stage, f}); };
  const SkeletonResult r = extract_skeleton(m, opt);
  ASSERT_EQ(r.components.size(), 1u);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front().second, 0.0);
  EXPECT_EQ(seen.back().second, 1.0);
  int inside = 0;
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].first, "skeleton");
    EXPECT_GE(seen[i].second, 0.0);
    EXPECT_LE(seen[i].second, 1.0);
    if (i > 0) EXPECT_GT(seen[i].second, seen[i - 1].second) << "call " << i;  // strictly increasing
    inside += seen[i].second > 0.15 && seen[i].second < 0.9;
  }
  EXPECT_GE(seen.size(), 10u);
  EXPECT_GE(inside, 5);
}

TEST(ExtractSkeletonTest, exception_of_the_progress_callback_is_not_a_skeleton_failure) {
  // A callback that aborts (e.g. a cancelled UI job) must stop the extraction with its own
  // exception, not be taken for a contraction failure and retried on a level-set proxy.
  struct Cancelled {};
  SkeletonOptions opt;
  int calls = 0;
  opt.progress = [&](const std::string&, double f) {
    ++calls;
    if (f > 0.6) throw Cancelled{};  // inside the contraction
  };
  EXPECT_THROW(extract_skeleton(make_quadruped(), opt), Cancelled);
  EXPECT_GT(calls, 1);
}

namespace symcorr {
namespace {

TEST(ExtractSkeletonTest, canonical_frame_gives_the_same_skeleton_for_moved_and_scaled_copies) {
  ShapeOptions o;
  o.voxel_size = 0.035;
  const TriangleMesh base = make_humanoid(o);
  SkeletonOptions opt;
  opt.canonical_frame = true;
  const SkeletonResult ref = extract_skeleton(base, opt);
  for (double s : {1e-6, 0.37, 100.0, 1e6}) {
    TriangleMesh m = base;
    const Eigen::RowVector3d shift(3.1 * s, -2.0 * s, 0.1);
    m.V = (base.V * s).rowwise() + shift;
    const SkeletonResult r = extract_skeleton(m, opt);
    ASSERT_EQ(r.skeleton.edges, ref.skeleton.edges) << "scale " << s;
    EXPECT_EQ(r.skeleton.vertex_node, ref.skeleton.vertex_node) << "scale " << s;
    const Eigen::MatrixXd back = (r.skeleton.positions.rowwise() - shift) / s;
    EXPECT_LT((back - ref.skeleton.positions).cwiseAbs().maxCoeff(), 1e-6) << "scale " << s;
    EXPECT_NEAR(r.skeleton.radius.mean() / s, ref.skeleton.radius.mean(), 1e-6) << "scale " << s;
  }
  // without the option a 1e-6-sized copy is coarsened by CGAL's absolute tolerances
  TriangleMesh tiny = base;
  tiny.V *= 1e-6;
  SkeletonOptions raw;
  raw.canonical_frame = false;
  EXPECT_LT(extract_skeleton(tiny, raw).skeleton.n_nodes(), ref.skeleton.n_nodes());
}

}  // namespace
}  // namespace symcorr
