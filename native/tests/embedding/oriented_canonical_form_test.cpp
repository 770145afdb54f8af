#include "symcorr/embedding/oriented_canonical_form.h"

#include <gtest/gtest.h>

#include <cmath>

#include "symcorr/shapes/procedural.h"

#include "helpers.h"

using namespace symcorr;

namespace {

using test::mirrored;

// A rigid motion: rotation about z by 0.7 rad and a translation.
TriangleMesh moved(const TriangleMesh& m) {
  TriangleMesh r = m;
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (int i = 0; i < r.n_vertices(); ++i) {
    const Eigen::RowVector3d p = m.V.row(i);
    r.V.row(i) << c * p[0] - s * p[1] + 2.0, s * p[0] + c * p[1] - 1.0, p[2] + 0.5;
  }
  return r;
}

struct SignCount {
  int decided = 0, same = 0, opposite = 0;
};

// Compare the chirality of triples of the first form's samples on both forms (same vertex ids).
SignCount compare(const OrientedCanonicalForm& a, const OrientedCanonicalForm& b) {
  SignCount c;
  const auto& s = a.samples;
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j)
      for (size_t k = j + 1; k < s.size(); ++k) {
        const double x = canonical_chirality(a, s[i], s[j], s[k]), y = canonical_chirality(b, s[i], s[j], s[k]);
        if (std::abs(x) < 0.1 || std::abs(y) < 0.1) continue;
        ++c.decided;
        (x > 0) == (y > 0) ? ++c.same : ++c.opposite;
      }
  return c;
}

}  // namespace

TEST(OrientedCanonicalFormTest, quadruped_is_decided_and_its_mirror_image_flips_every_triple) {
  const TriangleMesh m = make_quadruped();
  const HeatMethodSolver heat(m);
  const OrientedCanonicalForm P = oriented_canonical_form(m, heat);
  EXPECT_TRUE(P.decided);
  EXPECT_GT(P.volume_ratio, 0.8);
  EXPECT_EQ(static_cast<int>(P.samples.size()), 32);
  for (int axis : {0, 1}) {  // head/tail mirror and left/right mirror
    const TriangleMesh mm = mirrored(m, axis);
    const OrientedCanonicalForm Q = oriented_canonical_form(mm, HeatMethodSolver(mm));
    ASSERT_TRUE(Q.decided);
    const SignCount c = compare(P, Q);
    EXPECT_GT(c.decided, 100) << "axis " << axis;
    // The frame is fixed by the surface orientation, not by the (intrinsic, mirror-blind) MDS.
    EXPECT_LE(c.same, c.decided / 50) << "axis " << axis;
  }
}

TEST(OrientedCanonicalFormTest, rigid_motion_keeps_every_triple) {
  const TriangleMesh m = make_quadruped();
  const OrientedCanonicalForm P = oriented_canonical_form(m, HeatMethodSolver(m));
  const TriangleMesh mm = moved(m);
  const OrientedCanonicalForm Q = oriented_canonical_form(mm, HeatMethodSolver(mm));
  ASSERT_TRUE(P.decided && Q.decided);
  const SignCount c = compare(P, Q);
  EXPECT_GT(c.decided, 100);
  EXPECT_LE(c.opposite, c.decided / 50);
}

TEST(OrientedCanonicalFormTest, humanoid_frame_is_decided_by_a_later_axis_if_needed) {
  const TriangleMesh m = make_humanoid();
  const OrientedCanonicalForm P = oriented_canonical_form(m, HeatMethodSolver(m));
  EXPECT_TRUE(P.decided) << "volume ratio " << P.volume_ratio << " axis " << P.third_axis;
  EXPECT_GE(P.third_axis, 2);
  const TriangleMesh mm = mirrored(m, 0);
  const OrientedCanonicalForm Q = oriented_canonical_form(mm, HeatMethodSolver(mm));
  const SignCount c = compare(P, Q);
  EXPECT_GT(c.decided, 50);
  EXPECT_LE(c.same, c.decided / 50);
}

TEST(OrientedCanonicalFormTest, tiny_or_split_meshes_give_an_undecided_or_partial_form) {
  TriangleMesh tri;
  tri.V.resize(3, 3);
  tri.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  tri.F.resize(1, 3);
  tri.F << 0, 1, 2;
  const OrientedCanonicalForm t = oriented_canonical_form(tri, HeatMethodSolver(tri));
  EXPECT_FALSE(t.decided);
  // Two components: only the larger one is embedded; the other sits at the centroid.
  const TriangleMesh big = make_quadruped(), small = make_stick(0.3, 0.03);
  TriangleMesh both = merge_meshes({big, small});
  const OrientedCanonicalForm b = oriented_canonical_form(both, HeatMethodSolver(both));
  EXPECT_TRUE(b.decided);
  int in = 0;
  for (bool x : b.in_component) in += x;
  EXPECT_EQ(in, big.n_vertices());
  EXPECT_DOUBLE_EQ(canonical_chirality(b, big.n_vertices(), b.samples[0], b.samples[1]), 0.0);
}

TEST(OrientedCanonicalFormTest, every_large_component_gets_its_own_frame) {
  // Two copies of the quadruped side by side (two figures that only touch) and a small stick.
  const TriangleMesh q = make_quadruped(), stick = make_stick(0.3, 0.03);
  TriangleMesh second = q;
  second.V.col(0).array() += 1.5 * (q.V.col(0).maxCoeff() - q.V.col(0).minCoeff());
  const TriangleMesh all = merge_meshes({q, second, stick});
  const HeatMethodSolver heat(all);
  const std::vector<OrientedCanonicalForm> forms = oriented_canonical_forms(all, heat);
  ASSERT_EQ(forms.size(), 2u);  // the stick is below 0.1 x the largest area
  const int n = q.n_vertices();
  int in0 = 0, in1 = 0;
  for (int v = 0; v < all.n_vertices(); ++v) {
    in0 += forms[0].in_component[v];
    in1 += forms[1].in_component[v];
    EXPECT_FALSE(forms[0].in_component[v] && forms[1].in_component[v]);
  }
  EXPECT_EQ(in0, n);
  EXPECT_EQ(in1, n);
  EXPECT_NE(forms[0].component, forms[1].component);
  // Both frames are decided and give the same handedness to corresponding triples: the copy is
  // a translation, which keeps the orientation.
  ASSERT_TRUE(forms[0].decided && forms[1].decided);
  const OrientedCanonicalForm& a = forms[0].in_component[0] ? forms[0] : forms[1];
  const OrientedCanonicalForm& b = forms[0].in_component[0] ? forms[1] : forms[0];
  int decided = 0, same = 0;
  const auto& s = a.samples;
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j)
      for (size_t k = j + 1; k < s.size(); ++k) {
        const double x = canonical_chirality(a, s[i], s[j], s[k]);
        const double y = canonical_chirality(b, s[i] + n, s[j] + n, s[k] + n);
        if (std::abs(x) < 0.1 || std::abs(y) < 0.1) continue;
        ++decided;
        same += (x > 0) == (y > 0);
      }
  EXPECT_GT(decided, 100);
  EXPECT_GE(same, decided - decided / 50);
  // The single-form call is the largest component's form; the share limit can keep only it.
  EXPECT_EQ(oriented_canonical_forms(all, heat, {}, 2.0).size(), 1u);
  // Given points, only components holding three of them get a form.
  const std::vector<int> in_second = {n + 1, n + 2, n + 3, 0, 1};  // three on the copy, two on the first
  const auto only = oriented_canonical_forms(all, heat, {}, 0.1, in_second);
  ASSERT_EQ(only.size(), 1u);
  EXPECT_TRUE(only[0].in_component[n + 1]);
  EXPECT_FALSE(only[0].in_component[0]);
}

TEST(OrientedCanonicalFormTest, check_forms_reuse_the_first_samples_of_one_sequence) {
  const TriangleMesh m = make_quadruped();
  const OrientedCanonicalForm P = oriented_canonical_form(m, HeatMethodSolver(m));
  const std::vector<int> counts = CanonicalFormOptions{}.check_samples;
  ASSERT_EQ(P.checks.size(), counts.size());
  for (size_t c = 0; c < counts.size(); ++c) {
    const OrientedCanonicalForm& Q = P.checks[c];
    ASSERT_EQ(static_cast<int>(Q.samples.size()), counts[c]);
    // Farthest-point sampling is greedy: a shorter sequence is a prefix of a longer one.
    const size_t common = std::min(Q.samples.size(), P.samples.size());
    for (size_t i = 0; i < common; ++i) EXPECT_EQ(Q.samples[i], P.samples[i]) << "check " << c << " sample " << i;
    EXPECT_TRUE(Q.decided);
    EXPECT_TRUE(Q.checks.empty());
  }
  CanonicalFormOptions none;
  none.check_samples.clear();
  const OrientedCanonicalForm R = oriented_canonical_form(m, HeatMethodSolver(m), none);
  EXPECT_TRUE(R.checks.empty());
  EXPECT_EQ(R.samples, P.samples);
  EXPECT_EQ(R.third_axis, P.third_axis);
}

TEST(OrientedCanonicalFormTest, stable_chirality_needs_the_same_sign_in_every_check_form) {
  const TriangleMesh m = make_quadruped();
  OrientedCanonicalForm P = oriented_canonical_form(m, HeatMethodSolver(m));
  ASSERT_FALSE(P.checks.empty());
  const double min_chirality = 0.05;
  const auto& s = P.samples;
  int stable = 0, total = 0;
  for (size_t i = 0; i + 2 < s.size(); i += 2) {
    const double h = canonical_chirality(P, s[i], s[i + 1], s[i + 2]);
    const double k = stable_canonical_chirality(P, s[i], s[i + 1], s[i + 2]);
    EXPECT_TRUE(k == 0.0 || k == h);  // the main form's value or nothing
    if (std::abs(h) >= min_chirality) ++total;
    if (k != 0.0) ++stable;
  }
  EXPECT_GT(stable, total / 2) << "a quadruped's frame is stable over the sample counts";
  // A check form whose third axis is mirrored contradicts every confident triple.
  P.checks[0].positions.col(2) = -P.checks[0].positions.col(2);
  P.checks[0].centroid[2] = -P.checks[0].centroid[2];
  for (size_t i = 0; i + 2 < s.size(); i += 2)
    EXPECT_EQ(stable_canonical_chirality(P, s[i], s[i + 1], s[i + 2]), 0.0) << i;
  // An undecided check form has no say.
  P.checks[0].decided = false;
  for (size_t i = 0; i + 2 < s.size(); i += 2) {
    const double k = stable_canonical_chirality(P, s[i], s[i + 1], s[i + 2]);
    EXPECT_TRUE(k == 0.0 || k == canonical_chirality(P, s[i], s[i + 1], s[i + 2]));
  }
}
