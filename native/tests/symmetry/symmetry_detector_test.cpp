#include "symcorr/symmetry/symmetry_detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/extract_skeleton.h"

using namespace symcorr;

namespace {

struct Detected {
  Skeleton skel;
  SymmetryInfo sym;
};

Detected detect(const TriangleMesh& m, const SymmetryOptions& o = {}) {
  Detected d;
  d.skel = extract_skeleton(m).skeleton;
  std::vector<bool> f(d.skel.n_nodes());
  for (int i = 0; i < d.skel.n_nodes(); ++i) f[i] = d.skel.kind[i] != NodeKind::Regular;
  d.sym = detect_symmetry(d.skel, f, o);
  return d;
}

}  // namespace

TEST(SymmetryDetectorTest, humanoid_has_a_spine_axis_and_hand_and_foot_pairs) {
  const Detected d = detect(make_humanoid());
  ASSERT_TRUE(d.sym.symmetry_found);
  ASSERT_EQ(d.sym.axes.size(), 1u);
  ASSERT_EQ(d.sym.pairs.size(), 2u);
  // Each pair is mirror-symmetric about x = 0: opposite x, equal height.
  for (const auto& p : d.sym.pairs) {
    const Eigen::RowVector3d a = d.skel.positions.row(p[0]), b = d.skel.positions.row(p[1]);
    EXPECT_LT(a[0] * b[0], 0.0);
    EXPECT_NEAR(a[2], b[2], 0.05);
    EXPECT_NEAR(std::abs(a[0]), std::abs(b[0]), 0.05);
    EXPECT_EQ(d.sym.partner[p[0]], p[1]);
    EXPECT_GE(d.sym.symmetry_core[p[0]], 0);
  }
  // The axis runs between the hips (low) and the shoulders (high), along x = 0.
  for (int v : d.sym.axes[0]) EXPECT_LT(std::abs(d.skel.positions(v, 0)), 0.05);
}

TEST(SymmetryDetectorTest, octopus_legs_form_one_group) {
  const Detected d = detect(make_octopus(8));
  ASSERT_EQ(d.sym.groups.size(), 1u);
  EXPECT_EQ(d.sym.groups[0].size(), 8u);
  for (int v : d.sym.groups[0]) EXPECT_EQ(d.sym.group_of[v], 0);
}

TEST(SymmetryDetectorTest, quadruped_legs_are_pairs_not_a_group_with_the_tail) {
  // Facing +x, mirror-symmetric about y = 0: the front and the hind legs are the two pairs. Each
  // leg also resembles the tail (hips) or the neck (shoulders), but much less than its partner.
  for (double voxel : {0.03, 0.02}) {
    ShapeOptions so;
    so.voxel_size = voxel;
    const Detected d = detect(make_quadruped(so));
    EXPECT_TRUE(d.sym.groups.empty()) << "voxel " << voxel;
    ASSERT_EQ(d.sym.pairs.size(), 2u) << "voxel " << voxel;
    for (const auto& p : d.sym.pairs) {
      const Eigen::RowVector3d a = d.skel.positions.row(p[0]), b = d.skel.positions.row(p[1]);
      EXPECT_LT(a[1] * b[1], 0.0);                // opposite sides
      EXPECT_NEAR(a[0], b[0], 0.05);              // both front or both hind
      EXPECT_LT(std::max(a[2], b[2]), 0.2);       // feet, not the head or the tail tip
    }
    // Every pair joining links into a group without the margin (1 = the old rule).
    SymmetryOptions all;
    all.group_score_margin = 1.0;
    EXPECT_FALSE(detect(make_quadruped(so), all).sym.groups.empty()) << "voxel " << voxel;
  }
}

TEST(SymmetryDetectorTest, torus_and_stick_have_no_symmetry_axis) {
  EXPECT_FALSE(detect(make_torus()).sym.symmetry_found);
  EXPECT_FALSE(detect(make_stick()).sym.symmetry_found);
}

TEST(SymmetryDetectorTest, strict_filters_find_fewer_pairs) {
  SymmetryOptions strict;
  strict.similarity_tolerance = 1e-6;
  strict.distance_tolerance = 1e-6;
  const Detected d = detect(make_humanoid(), strict);
  EXPECT_TRUE(d.sym.pairs.empty());
  EXPECT_FALSE(d.sym.symmetry_found);
}

namespace {

// A skeleton graph built by hand: chains of nodes 0.05 apart between given points.
struct GraphBuilder {
  std::vector<Eigen::RowVector3d> pos;
  std::vector<double> rad;
  std::vector<std::array<int, 2>> edges;
  int node(const Eigen::RowVector3d& p, double r) {
    pos.push_back(p);
    rad.push_back(r);
    return static_cast<int>(pos.size()) - 1;
  }
  int chain(int from, const Eigen::RowVector3d& to, double r) {
    const Eigen::RowVector3d a = pos[from];
    const int steps = std::max(1, static_cast<int>(std::round((to - a).norm() / 0.05)));
    int prev = from;
    for (int k = 1; k <= steps; ++k) {
      const int v = node(a + (to - a) * (double(k) / steps), r);
      edges.push_back({std::min(prev, v), std::max(prev, v)});
      prev = v;
    }
    return prev;
  }
  Skeleton build() const {
    Skeleton s;
    s.positions.resize(static_cast<int>(pos.size()), 3);
    s.radius.resize(static_cast<int>(pos.size()));
    for (size_t i = 0; i < pos.size(); ++i) {
      s.positions.row(static_cast<int>(i)) = pos[i];
      s.radius[static_cast<int>(i)] = rad[i];
    }
    s.edges = edges;
    s.edge_is_joint.assign(edges.size(), false);
    s.node_component.assign(pos.size(), 0);
    update_node_kinds(s);
    return s;
  }
};

// Hips, shoulders, head, two legs, two arms ending in hands with three fingers each.
Skeleton stick_figure(std::vector<int>& hands) {
  GraphBuilder g;
  const int hip = g.node({0, 0, 0}, 0.12);
  const int shoulder = g.chain(hip, {0, 0, 0.8}, 0.12);
  g.chain(shoulder, {0, 0, 1.2}, 0.09);  // head
  g.chain(hip, {-0.2, 0, -0.9}, 0.06);
  g.chain(hip, {0.2, 0, -0.9}, 0.06);
  for (double side : {-1.0, 1.0}) {
    const int hand = g.chain(shoulder, {side * 0.7, 0, 0.8}, 0.04);
    hands.push_back(hand);
    for (double dz : {-0.06, 0.0, 0.06}) g.chain(hand, {side * 0.92, 0, 0.8 + dz}, 0.012);
  }
  return g.build();
}

}  // namespace

TEST(SymmetryDetectorTest, a_hand_at_the_end_of_a_symmetric_arm_is_not_a_star_axis) {
  std::vector<int> hands;
  const Skeleton s = stick_figure(hands);
  std::vector<bool> f(s.n_nodes());
  for (int i = 0; i < s.n_nodes(); ++i) f[i] = s.kind[i] != NodeKind::Regular;
  const SymmetryInfo sym = detect_symmetry(s, f, {});
  ASSERT_TRUE(sym.symmetry_found);
  // The hands are a symmetric pair (the far ends of the arms); neither is a symmetry axis of
  // its own, so the structure diagnosis does not cut an arm off as a separate sub-part.
  EXPECT_EQ(sym.partner[hands[0]], hands[1]);
  for (const auto& axis : sym.axes)
    for (int h : hands) EXPECT_FALSE(axis.size() == 1 && axis[0] == h) << "hand " << h << " is a star axis";
  // The fingers of each hand are paired by the recursion below the hand pair.
  int finger_pairs = 0;
  for (const auto& p : sym.pairs)
    if (std::abs(s.positions(p[0], 0)) > 0.8 && std::abs(s.positions(p[1], 0)) > 0.8) ++finger_pairs;
  EXPECT_GE(finger_pairs, 2);
}

TEST(SymmetryDetectorTest, with_axes_avoiding_paired_links_no_axis_runs_along_an_arm) {
  std::vector<int> hands;
  const Skeleton s = stick_figure(hands);
  std::vector<bool> f(s.n_nodes());
  for (int i = 0; i < s.n_nodes(); ++i) f[i] = s.kind[i] != NodeKind::Regular;
  SymmetryOptions o;
  o.axes_avoid_paired_links = true;
  const SymmetryInfo sym = detect_symmetry(s, f, o);
  ASSERT_FALSE(sym.axes.empty());
  for (const auto& axis : sym.axes)
    for (int v : axis) EXPECT_LT(std::abs(s.positions(v, 0)), 1e-9) << "axis node " << v << " off the spine";
  EXPECT_EQ(sym.partner[hands[0]], hands[1]);
}

