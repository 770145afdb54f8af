// Tip junctions: junctions that end a limb with stubby fingers (features/feature_nodes.h).
#include <gtest/gtest.h>

#include "symcorr/features/feature_nodes.h"
#include "symcorr/features/skeleton_links.h"

using namespace symcorr;

namespace {

// A body junction 0 with two long legs (ends 1, 2) and an arm 0–3–4 (length 4) ending in a hand
// junction 4 with two fingers (ends 5, 6, lengths 0.5 and 0.7). Every radius is `hand_radius`.
struct Hand {
  Skeleton s;
  std::vector<FeatureNode> features;
  std::vector<SkeletonLink> links;
  explicit Hand(double hand_radius) {
    s.positions.resize(7, 3);
    s.positions << 0, 0, 0,  -2, -3, 0,  2, -3, 0,  0, 2, 0,  0, 4, 0,  0.3, 4.4, 0,  -0.4, 4.57, 0;
    s.edges = {{0, 1}, {0, 2}, {0, 3}, {3, 4}, {4, 5}, {4, 6}};
    s.vertex_node = {0, 1, 2, 3, 4, 5, 6};
    normalize_skeleton(s);
    s.radius = Eigen::VectorXd::Constant(7, hand_radius);
    std::vector<bool> is_feature(7, false);
    for (int i = 0; i < 7; ++i)
      if (s.kind[i] != NodeKind::Regular) {
        features.push_back({i, s.kind[i], i});
        is_feature[i] = true;
      }
    links = skeleton_links(s, is_feature);
  }
  bool tip(int node, double stub, double limb) const {
    const std::vector<bool> t = find_tip_junctions(s, features, links, TipJunctionRule{stub, limb});
    for (size_t f = 0; f < features.size(); ++f)
      if (features[f].node == node) return t[f];
    return false;
  }
};

}  // namespace

TEST(TipJunctionTest, hand_with_stubby_fingers_is_a_tip_and_the_hip_is_not) {
  const Hand h(0.6);  // fingers 0.5, 0.7 < 1.5 × 0.6; arm 4 ≥ 3 × 0.6
  ASSERT_EQ(h.s.kind[4], NodeKind::Junction);
  EXPECT_TRUE(h.tip(4, 1.5, 3.0));
  EXPECT_FALSE(h.tip(0, 1.5, 3.0));  // its end branches (legs, 3.6 long) are not stubs
  for (int end : {1, 2, 5, 6}) EXPECT_FALSE(h.tip(end, 1.5, 3.0));
}

TEST(TipJunctionTest, long_fingers_short_arm_or_off_give_no_tip) {
  const Hand h(0.6);
  EXPECT_FALSE(h.tip(4, 1.0, 3.0));   // the 0.7 finger is not shorter than 0.6
  EXPECT_FALSE(h.tip(4, 1.5, 7.0));   // the arm (4) is shorter than 7 × 0.6
  EXPECT_FALSE(h.tip(4, 0.0, 3.0));   // off
  const Hand fat(2.0);                // fingers stubby, but the arm is only 2 radii long
  EXPECT_FALSE(fat.tip(4, 1.5, 3.0));
}
