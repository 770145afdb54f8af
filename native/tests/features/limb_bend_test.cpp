#include "symcorr/features/limb_bend.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"
#include "helpers.h"

using namespace symcorr;

namespace {

using test::mirrored;

TriangleMesh turned(const TriangleMesh& m) {
  TriangleMesh r = m;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.2, Eigen::Vector3d(0.3, 1, -0.4).normalized()).toRotationMatrix();
  r.V = ((m.V * R.transpose()) * 0.01).rowwise() + Eigen::RowVector3d(5, 0, -2);
  return r;
}

// Decided limb bends by the features' surface vertices (the same vertex ids on every copy).
std::map<int, double> bends_by_vertex(const PreparedShape& s) {
  std::map<int, double> out;
  for (int f = 0; f < s.n_features(); ++f)
    if (std::abs(s.limb_bend[f]) >= kLimbBendMinChirality) out[s.features[f].surface_vertex] = s.limb_bend[f];
  return out;
}

}  // namespace

TEST(LimbBendTest, the_two_feet_of_a_pair_are_on_opposite_sides) {
  const PreparedShape P = prepare_shape(make_humanoid_with_feet());
  int pairs = 0;
  for (int f = 0; f < P.n_features(); ++f) {
    const int g = P.partner[f];
    if (g < f || std::abs(P.limb_bend[f]) < kLimbBendMinChirality) continue;
    ++pairs;
    EXPECT_LT(P.limb_bend[f] * P.limb_bend[g], 0.0) << "features " << f << " and " << g;
  }
  EXPECT_GE(pairs, 1);  // at least the feet, which point forward
  for (int f = 0; f < P.n_features(); ++f)
    if (P.partner[f] < 0) EXPECT_EQ(P.limb_bend[f], 0.0);
}

TEST(LimbBendTest, a_rigid_motion_keeps_every_side_and_the_mirror_image_flips_every_side) {
  const TriangleMesh mesh = make_humanoid_with_feet();
  const auto a = bends_by_vertex(prepare_shape(mesh));
  const auto b = bends_by_vertex(prepare_shape(turned(mesh)));
  const auto m = bends_by_vertex(prepare_shape(mirrored(mesh)));
  ASSERT_GE(a.size(), 2u);
  int compared = 0;
  for (const auto& [v, c] : a) {
    if (b.count(v)) {
      EXPECT_GT(c * b.at(v), 0.0) << "vertex " << v;
      ++compared;
    }
    if (m.count(v)) {
      EXPECT_LT(c * m.at(v), 0.0) << "vertex " << v;
      ++compared;
    }
  }
  EXPECT_GE(compared, 4);
}

TEST(LimbBendTest, the_mirror_image_is_matched_side_for_side_not_vertex_for_vertex) {
  // Matching a shape with its mirror image: the orientation-preserving answer sends each foot to
  // the mirror's foot on the same side of its own body, i.e. the mirror of the other foot.
  const TriangleMesh mesh = make_humanoid_with_feet();
  const PreparedShape P = prepare_shape(mesh), M = prepare_shape(mirrored(mesh));
  const MatchResult r = match_prepared(P, M, MatchOptions{});
  int feet = 0;
  for (const auto& x : r.matches) {
    const double a = P.limb_bend[x.source], b = M.limb_bend[x.target];
    if (std::abs(a) < kLimbBendMinChirality || std::abs(b) < kLimbBendMinChirality) continue;
    ++feet;
    EXPECT_GT(a * b, 0.0);
    // The target is not the source's own (mirrored) vertex: that would be the other side.
    EXPECT_NE(P.features[x.source].surface_vertex, M.features[x.target].surface_vertex);
  }
  EXPECT_GE(feet, 2);
  EXPECT_GT(r.limb_agree, 0);
  EXPECT_EQ(r.limb_disagree, 0);
}
