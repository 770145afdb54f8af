// Tests of the per-sub-skeleton MDS embedding (symcorr/embedding/skeleton_embedding.h).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/embedding/skeleton_embedding.h"
#include "symcorr/geodesics/skeleton_geodesics.h"

namespace symcorr {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Builder of synthetic skeletons: chains of unit-length edges.
struct Builder {
  std::vector<Eigen::RowVector3d> pos;
  std::vector<std::array<int, 2>> edges;

  int add(const Eigen::RowVector3d& p) {
    pos.push_back(p);
    return static_cast<int>(pos.size()) - 1;
  }
  void link(int a, int b) { edges.push_back({std::min(a, b), std::max(a, b)}); }
  /// `count` new nodes from `from`, each one unit step along the direction
  /// turned by `bend` radians per node in the plane of `dir` and `side`
  /// (a bent arm). Returns the last node.
  int arm(int from, Eigen::RowVector3d dir, const Eigen::RowVector3d& side, int count, double bend = 0.0) {
    int prev = from;
    dir.normalize();
    const Eigen::RowVector3d s = (side - side.dot(dir) * dir).normalized();
    for (int i = 0; i < count; ++i) {
      const double a = bend * i;
      const Eigen::RowVector3d step = std::cos(a) * dir + std::sin(a) * s;
      const int v = add(pos[prev] + step);
      link(prev, v);
      prev = v;
    }
    return prev;
  }
  Skeleton build() const {
    Skeleton s;
    const int n = static_cast<int>(pos.size());
    s.positions.resize(n, 3);
    for (int i = 0; i < n; ++i) s.positions.row(i) = pos[i];
    s.radius = Eigen::VectorXd::Ones(n);
    s.edges = edges;
    s.node_component.assign(n, 0);
    s.edge_is_joint.assign(edges.size(), false);
    update_node_kinds(s);
    return s;
  }
};

/// Comb: a spine of `spine` nodes, a tooth of `tooth` nodes every `every` spine nodes.
Skeleton comb(int spine, int every, int tooth) {
  Builder b;
  const int first = b.add({0, 0, 0});
  int last = b.arm(first, {1, 0, 0}, {0, 1, 0}, spine - 1, 0.01);
  (void)last;
  for (int s = every / 2; s < spine; s += every) b.arm(s, {0, 1, 0.3}, {0, 0, 1}, tooth, 0.05);
  return b.build();
}

/// Star: a centre and `arms` arms of `len` nodes each, in different 3D directions.
Skeleton star(int arms, int len) {
  Builder b;
  const int c = b.add({0, 0, 0});
  for (int a = 0; a < arms; ++a) {
    const double t = 2.0 * kPi * a / arms;
    b.arm(c, {std::cos(t), std::sin(t), 0.3 * std::sin(3 * t)}, {0, 0, 1}, len, 0.03);
  }
  return b.build();
}

double dist(const SkeletonEmbedding& e, int a, int b) { return (e.positions.row(a) - e.positions.row(b)).norm(); }

/// Largest distance of the part's positions from the line through its first
/// and last node (collinearity measure).
double max_off_line(const RowMatrixX3d& p, int first, int last) {
  const Eigen::RowVector3d a = p.row(first), d = (p.row(last) - p.row(first)).normalized();
  double worst = 0.0;
  for (int i = first; i <= last; ++i) {
    const Eigen::RowVector3d r = p.row(i) - a;
    worst = std::max(worst, (r - r.dot(d) * d).norm());
  }
  return worst;
}

TEST(SkeletonEmbeddingTest, bent_path_embeds_to_collinear_points_with_unit_spacing) {
  Builder b;
  const int first = b.add({0, 0, 0});
  b.arm(first, {1, 0, 0}, {0, 1, 1}, 24, 0.35);  // a strongly curled chain of 25 nodes
  const Skeleton s = b.build();
  const SkeletonEmbedding e = embed_skeleton(s);
  ASSERT_EQ(e.positions.rows(), 25);
  EXPECT_EQ(e.n_parts, 1);
  EXPECT_LT(max_off_line(e.positions, 0, 24), 1e-6);
  for (int i = 0; i + 1 < 25; ++i) EXPECT_NEAR(dist(e, i, i + 1), 1.0, 1e-6) << i;
  EXPECT_NEAR(dist(e, 0, 24), 24.0, 1e-6);
  EXPECT_LT(e.part_normalized_stress[0], 1e-12);
  // Principal axes: the line is the x axis.
  EXPECT_LT(e.positions.col(1).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(e.positions.col(2).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SkeletonEmbeddingTest, subsampled_path_is_still_exact) {
  Builder b;
  const int first = b.add({0, 0, 0});
  b.arm(first, {1, 0, 0}, {0, 1, 0}, 59, 0.2);
  const Skeleton s = b.build();
  SkeletonEmbeddingOptions o;
  o.max_nodes_per_part = 12;
  const SkeletonEmbedding e = embed_skeleton(s, {}, o);
  EXPECT_EQ(e.part_landmarks[0], 12);
  EXPECT_EQ(e.part_size[0], 60);
  EXPECT_LT(max_off_line(e.positions, 0, 59), 1e-6);
  for (int i = 0; i + 1 < 60; ++i) EXPECT_NEAR(dist(e, i, i + 1), 1.0, 1e-6) << i;
}

/// Y-shaped skeleton: a junction (node 0) and arms of 6, 9 and 12 unit edges.
/// With `bent`, the arms are curled and squeezed together; otherwise straight at 120°.
Skeleton y_skeleton(bool bent, int ends[3]) {
  Builder b;
  const int c = b.add({0, 0, 0});
  if (bent) {
    ends[0] = b.arm(c, {1, 0.2, 0}, {0, 0, 1}, 6, 0.3);
    ends[1] = b.arm(c, {1, -0.2, 0}, {0, 0, -1}, 9, 0.2);
    ends[2] = b.arm(c, {1, 0, 0.2}, {0, 1, 0}, 12, -0.15);
  } else {
    const int len[3] = {6, 9, 12};
    for (int a = 0; a < 3; ++a)
      ends[a] = b.arm(c, {std::cos(2 * kPi * a / 3), std::sin(2 * kPi * a / 3), 0}, {0, 0, 1}, len[a]);
  }
  return b.build();
}

TEST(SkeletonEmbeddingTest, y_shaped_skeleton_has_three_straight_spread_arms_of_the_right_lengths) {
  int ends[3];
  const Skeleton s = y_skeleton(true, ends);
  const SkeletonEmbedding e = embed_skeleton(s);
  EXPECT_EQ(e.n_parts, 1);
  const int c = 0;
  const double len[3] = {6, 9, 12};
  const int first[3] = {1, 7, 16};  // first node of each arm
  for (int a = 0; a < 3; ++a) {
    // Least-squares MDS of a tree metric stretches the arms near the junction
    // (leaf-to-leaf geodesics exceed what three straight arms can realize), so
    // arms come out somewhat longer: measured 1.19, 1.09, 1.05.
    const double ratio = dist(e, c, ends[a]) / len[a];
    EXPECT_GT(ratio, 1.0) << a;
    EXPECT_LT(ratio, 1.25) << a;
    // Each arm is straight: end-to-junction distance equals the embedded arm length.
    double along = dist(e, c, first[a]);
    for (int v = first[a]; v < ends[a]; ++v) along += dist(e, v, v + 1);
    EXPECT_NEAR(dist(e, c, ends[a]) / along, 1.0, 2e-3) << a;
  }
  EXPECT_LT(dist(e, c, ends[0]), dist(e, c, ends[1]));
  EXPECT_LT(dist(e, c, ends[1]), dist(e, c, ends[2]));
  for (int a = 0; a < 3; ++a)
    for (int bb = a + 1; bb < 3; ++bb) {
      // Ends are spread: their distance close to the geodesic sum (measured 0.94–0.97).
      const double r = dist(e, ends[a], ends[bb]) / (len[a] + len[bb]);
      EXPECT_GT(r, 0.9) << a << " " << bb;
      EXPECT_LE(r, 1.0) << a << " " << bb;
      const Eigen::RowVector3d u = (e.positions.row(ends[a]) - e.positions.row(c)).normalized();
      const Eigen::RowVector3d v = (e.positions.row(ends[bb]) - e.positions.row(c)).normalized();
      EXPECT_LT(u.dot(v), -0.3) << a << " " << bb;  // angle well above 90° (120° for a planar Y)
    }
  EXPECT_LT(e.part_normalized_stress[0], 0.01);
  EXPECT_NEAR(e.positions.colwise().mean().norm(), 0.0, 1e-9);
  // A planar configuration: the third principal axis is empty.
  EXPECT_LT(e.positions.col(2).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SkeletonEmbeddingTest, embedding_is_pose_invariant) {
  int ends_bent[3], ends_straight[3];
  const SkeletonEmbedding a = embed_skeleton(y_skeleton(true, ends_bent));
  const SkeletonEmbedding b = embed_skeleton(y_skeleton(false, ends_straight));
  ASSERT_EQ(a.positions.rows(), b.positions.rows());
  double worst = 0.0;
  for (int i = 0; i < a.positions.rows(); ++i)
    for (int j = i + 1; j < a.positions.rows(); ++j) worst = std::max(worst, std::abs(dist(a, i, j) - dist(b, i, j)));
  EXPECT_LT(worst, 1e-6);  // same geodesics, same embedding up to a rigid motion
}

TEST(SkeletonEmbeddingTest, broken_edges_give_separate_centred_parts) {
  // Chain A (nodes 0..9) – broken joint – chain B (10..19) – joint – isolated-by-break node 20.
  Builder b;
  const int a0 = b.add({0, 0, 0});
  const int a1 = b.arm(a0, {1, 0, 0}, {0, 1, 0}, 9, 0.1);
  const int b0 = b.add({12, 0, 0});
  const int b1 = b.arm(b0, {0, 1, 0}, {0, 0, 1}, 9, 0.2);
  const int lone = b.add({30, 30, 30});
  b.link(a1, b0);  // edge 18
  b.link(b1, lone);  // edge 19
  const Skeleton s = b.build();
  ASSERT_EQ(s.n_edges(), 20);
  std::vector<bool> broken(20, false);
  broken[18] = broken[19] = true;
  const SkeletonEmbedding e = embed_skeleton(s, broken);
  ASSERT_EQ(e.n_parts, 3);
  ASSERT_EQ(e.part.size(), 21u);
  for (int v = 0; v < 10; ++v) EXPECT_EQ(e.part[v], 0);
  for (int v = 10; v < 20; ++v) EXPECT_EQ(e.part[v], 1);
  EXPECT_EQ(e.part[20], 2);
  EXPECT_EQ(e.part_size, (std::vector<int>{10, 10, 1}));
  for (int p = 0; p < 3; ++p) {
    Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
    int cnt = 0;
    for (int v = 0; v < 21; ++v)
      if (e.part[v] == p) mean += e.positions.row(v), ++cnt;
    EXPECT_LT((mean / cnt).norm(), 1e-9) << p;
  }
  EXPECT_EQ(e.positions.row(lone).norm(), 0.0);
  // Each part is its own straight chain of unit spacing.
  EXPECT_NEAR(dist(e, a0, a1), 9.0, 1e-6);
  EXPECT_NEAR(dist(e, b0, b1), 9.0, 1e-6);
  // Without the break it is one 21-node chain.
  const SkeletonEmbedding whole = embed_skeleton(s);
  EXPECT_EQ(whole.n_parts, 1);
  EXPECT_NEAR(dist(whole, a0, lone), 9.0 + (s.positions.row(a1) - s.positions.row(b0)).norm() + 9.0 +
                                         (s.positions.row(b1) - s.positions.row(lone)).norm(),
              1e-6);
}

TEST(SkeletonEmbeddingTest, loops_keep_their_shape_when_subsampled) {
  // Lollipop: a ring of 40 nodes (closed chain at junction 0) and a 10-node tail.
  Builder b;
  const int n_ring = 40;
  for (int i = 0; i < n_ring; ++i) {
    const double t = 2 * kPi * i / n_ring;
    b.add({6.4 * std::cos(t), 6.4 * std::sin(t), 0.5 * std::sin(2 * t)});
  }
  for (int i = 0; i < n_ring; ++i) b.link(i, (i + 1) % n_ring);
  b.arm(0, {1, 0, 0}, {0, 0, 1}, 10, 0.0);
  const Skeleton lolli = b.build();
  SkeletonEmbeddingOptions o;
  o.max_nodes_per_part = 8;
  const SkeletonEmbedding e = embed_skeleton(lolli, {}, o);
  EXPECT_LE(e.part_landmarks[0], 8);
  EXPECT_TRUE(e.positions.allFinite());
  EXPECT_GT(dist(e, 0, 20), 8.0);  // geodesic 20, chord of the 6.4-radius ring 12.8
  EXPECT_GT(dist(e, 10, 30), 0.5 * dist(e, 0, 20));
  // Smallest budget: only the ends/junctions plus the 2 mandatory picks of the closed chain.
  o.max_nodes_per_part = 2;
  const SkeletonEmbedding m = embed_skeleton(lolli, {}, o);
  EXPECT_EQ(m.part_landmarks[0], 4);  // junction 0, tail end, 2 ring picks (soft cap)
  EXPECT_GT(dist(m, 0, 20), 5.0);
  EXPECT_GT(dist(m, 10, 30), 2.0);

  // Theta: two junctions joined by two parallel chains (10 and 16 edges) plus a tail on each.
  Builder t;
  const int j0 = t.add({0, 0, 0});
  const int j1 = t.add({8, 0, 0});
  const int upper_last = t.arm(j0, {1, 1, 0}, {0, 0, 1}, 9, 0.0);
  t.link(upper_last, j1);
  const int lower_last = t.arm(j0, {1, -1, 0}, {0, 0, 1}, 15, 0.1);
  t.link(lower_last, j1);
  t.arm(j0, {-1, 0, 0}, {0, 1, 0}, 5);
  t.arm(j1, {1, 0, 0}, {0, 1, 0}, 5);
  const Skeleton theta = t.build();
  const SkeletonEmbedding th = embed_skeleton(theta, {}, o);
  EXPECT_EQ(th.part_landmarks[0], 6);  // 2 junctions, 2 ends, 1 pick per parallel chain
  const int upper_mid = 2 + 4, lower_mid = 2 + 9 + 7;  // middle nodes of the two chains
  EXPECT_GT(dist(th, upper_mid, lower_mid), 3.0);      // the loop did not collapse onto one segment
  // Pure cycle (no ends or junctions) subsampled.
  Builder r;
  for (int i = 0; i < 30; ++i) r.add({std::cos(2 * kPi * i / 30), std::sin(2 * kPi * i / 30), 0});
  for (int i = 0; i < 30; ++i) r.link(i, (i + 1) % 30);
  o.max_nodes_per_part = 10;
  const SkeletonEmbedding ring = embed_skeleton(r.build(), {}, o);
  EXPECT_LE(ring.part_landmarks[0], 10);
  EXPECT_GT(dist(ring, 0, 15), 1.2);  // diameter of the unit ring ≈ 2 (geodesic π)
  EXPECT_GT(dist(ring, 7, 22), 1.2);
}

TEST(SkeletonEmbeddingTest, large_comb_skeleton_is_subsampled_and_close_to_the_full_embedding) {
  const Skeleton s = comb(100, 10, 30);  // 100 + 10 × 30 = 400 nodes
  ASSERT_EQ(s.n_nodes(), 400);
  const SkeletonEmbedding sub = embed_skeleton(s);  // default cap 300
  SkeletonEmbeddingOptions o;
  o.max_nodes_per_part = 1000;
  const SkeletonEmbedding full = embed_skeleton(s, {}, o);
  EXPECT_EQ(sub.n_parts, 1);
  EXPECT_LE(sub.part_landmarks[0], 300);
  EXPECT_EQ(full.part_landmarks[0], 400);
  EXPECT_TRUE(sub.positions.allFinite());
  // Centred over all nodes, interpolated ones included (SMACOF centres only the landmarks).
  EXPECT_LT(sub.positions.colwise().mean().norm(), 1e-9);
  // Principal axes: uncorrelated coordinates, decreasing variance.
  const Eigen::Matrix3d cov = sub.positions.transpose() * sub.positions;
  EXPECT_LT(std::abs(cov(0, 1)) + std::abs(cov(0, 2)) + std::abs(cov(1, 2)), 1e-9 * cov.trace());
  EXPECT_GE(cov(0, 0), cov(1, 1));
  EXPECT_GE(cov(1, 1), cov(2, 2));
  // Pairwise distances of the feature nodes (ends, junctions) agree.
  std::vector<int> feats;
  for (int v = 0; v < s.n_nodes(); ++v)
    if (s.kind[v] != NodeKind::Regular) feats.push_back(v);
  double worst = 0.0, scale = 0.0;
  for (size_t i = 0; i < feats.size(); ++i)
    for (size_t j = i + 1; j < feats.size(); ++j) {
      worst = std::max(worst, std::abs(dist(sub, feats[i], feats[j]) - dist(full, feats[i], feats[j])));
      scale = std::max(scale, dist(full, feats[i], feats[j]));
    }
  EXPECT_LT(worst / scale, 0.01);  // measured 0.0014
  EXPECT_LT(sub.part_normalized_stress[0], 0.05);
}

TEST(SkeletonEmbeddingTest, large_star_skeleton_finishes) {
  const Skeleton s = star(8, 50);  // 401 nodes
  const SkeletonEmbedding e = embed_skeleton(s);
  ASSERT_EQ(e.positions.rows(), 401);
  EXPECT_TRUE(e.positions.allFinite());
  EXPECT_LE(e.part_landmarks[0], 300);
  EXPECT_GT(e.total_ms, 0.0);
  EXPECT_GT(e.timings.get("smacof"), 0.0);
  // Arms span out: each arm end is far from the centre.
  for (int a = 0; a < 8; ++a) EXPECT_GT(dist(e, 0, 50 * (a + 1)) / 50.0, 0.8) << a;
}

TEST(SkeletonEmbeddingTest, deterministic) {
  const Skeleton s = comb(60, 7, 12);
  std::vector<bool> broken(s.n_edges(), false);
  broken[30] = true;
  const SkeletonEmbedding a = embed_skeleton(s, broken);
  const SkeletonEmbedding b = embed_skeleton(s, broken);
  EXPECT_TRUE((a.positions.array() == b.positions.array()).all());
  EXPECT_EQ(a.part, b.part);
  EXPECT_EQ(a.part_iterations, b.part_iterations);
  SkeletonEmbeddingOptions o;
  o.max_nodes_per_part = 40;
  const SkeletonEmbedding c = embed_skeleton(s, broken, o);
  const SkeletonEmbedding d = embed_skeleton(s, broken, o);
  EXPECT_TRUE((c.positions.array() == d.positions.array()).all());
}

TEST(SkeletonEmbeddingTest, empty_and_single_node_skeletons) {
  const SkeletonEmbedding e = embed_skeleton(Skeleton{});
  EXPECT_EQ(e.n_parts, 0);
  EXPECT_EQ(e.positions.rows(), 0);
  Builder b;
  b.add({3, 4, 5});
  const SkeletonEmbedding one = embed_skeleton(b.build());
  EXPECT_EQ(one.n_parts, 1);
  EXPECT_EQ(one.positions.row(0).norm(), 0.0);
}

TEST(SkeletonEmbeddingTest, invalid_inputs_throw) {
  const Skeleton s = star(3, 4);
  EXPECT_THROW(embed_skeleton(s, std::vector<bool>(2, false)), InvalidInputError);
  Skeleton nan = s;
  nan.positions(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(embed_skeleton(nan), InvalidInputError);
  Skeleton bad_edge = s;
  bad_edge.edges.push_back({0, 99});
  EXPECT_THROW(embed_skeleton(bad_edge), InvalidInputError);
  SkeletonEmbeddingOptions o;
  o.smacof.dimensions = 4;
  EXPECT_THROW(embed_skeleton(s, {}, o), InvalidInputError);
  o = {};
  o.max_nodes_per_part = 1;
  EXPECT_THROW(embed_skeleton(s, {}, o), InvalidInputError);
  o = {};
  o.smacof.init = SmacofInit::Given;
  EXPECT_THROW(embed_skeleton(s, {}, o), InvalidInputError);
}

}  // namespace
}  // namespace symcorr
