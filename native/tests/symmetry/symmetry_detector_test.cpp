#include "symcorr/symmetry/symmetry_detector.h"

#include <gtest/gtest.h>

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
