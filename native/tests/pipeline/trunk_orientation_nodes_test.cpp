#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

namespace {

// The quadruped with its tail stretched to about three times its length.
const TriangleMesh& long_tailed_quadruped() {
  static const TriangleMesh m = [] {
    std::vector<Primitive> p = quadruped_primitives();
    p.push_back(Primitive::capsule({-1.2, 0, 0.55}, {-2.6, 0, 0.35}, 0.04, 0.035));
    return mesh_from_primitives(p);
  }();
  return m;
}

double max_paired_trunk(const PreparedShape& S) {
  double m = 0;
  for (int f = 0; f < S.n_features(); ++f)
    if (S.partner[f] >= 0 && std::isfinite(S.trunk[f])) m = std::max(m, S.trunk[f]);
  return m;
}

}  // namespace

TEST(TrunkNormalizationTest, paired_limbs_set_the_scale_not_a_long_tail) {
  PrepareOptions o = MatchOptions::for_mode(MatchMode::Thesis).prepare;
  const PreparedShape S = prepare_shape(long_tailed_quadruped(), o);
  ASSERT_GT(max_paired_trunk(S), 0.0) << "no symmetric pair with a trunk distance";
  EXPECT_NEAR(max_paired_trunk(S), 1.0, 1e-9);
  double unpaired_max = 0;
  for (int f = 0; f < S.n_features(); ++f)
    if (S.partner[f] < 0 && std::isfinite(S.trunk[f])) unpaired_max = std::max(unpaired_max, S.trunk[f]);
  EXPECT_GT(unpaired_max, 1.0);  // the tail reaches beyond the legs

  o.trunk_by_paired = false;  // thesis eq. 3.2: the tail is the maximum
  const PreparedShape T = prepare_shape(long_tailed_quadruped(), o);
  for (int f = 0; f < T.n_features(); ++f)
    if (std::isfinite(T.trunk[f])) EXPECT_LE(T.trunk[f], 1.0 + 1e-9);
  EXPECT_LT(max_paired_trunk(T), 0.9);
}

TEST(TrunkNormalizationTest, orientation_nodes_are_the_ends_and_paired_non_core_junctions) {
  const PreparedShape S = prepare_shape(make_humanoid(), MatchOptions::for_mode(MatchMode::Thesis).prepare);
  ASSERT_EQ(static_cast<int>(S.orientation_node.size()), S.n_features());
  for (int f = 0; f < S.n_features(); ++f) {
    const int v = S.features[f].node;
    const bool core = std::find(S.structure.core_nodes.begin(), S.structure.core_nodes.end(), v) !=
                      S.structure.core_nodes.end();
    if (S.features[f].kind == NodeKind::End) EXPECT_TRUE(S.orientation_node[f]);
    if (core) EXPECT_FALSE(S.orientation_node[f]);
  }
}
