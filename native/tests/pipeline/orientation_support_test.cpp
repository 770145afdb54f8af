// The result says how firmly the surface orientation supports its left/right assignment, and
// flags results whose sides nothing supports.
#include <gtest/gtest.h>

#include <algorithm>

#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

TEST(OrientationSupportTest, a_shape_against_itself_is_supported_and_silent_tables_are_flagged) {
  const MatchOptions o;
  const PreparedShape P = prepare_shape(make_humanoid_with_feet(), o.prepare);
  const MatchResult r = match_prepared(P, P, o);
  ASSERT_FALSE(r.matches.empty());
  EXPECT_GT(r.orientation_agree, 0);
  EXPECT_EQ(r.orientation_disagree, 0);
  EXPECT_FALSE(r.sides_undecided);
  // The same shape with no confident handedness: its feet, which point forward, still say which
  // leg is which (features/limb_bend.h).
  PreparedShape Q = P;
  std::fill(Q.handedness.begin(), Q.handedness.end(), 0.0);
  std::fill(Q.root_handedness.begin(), Q.root_handedness.end(), 0.0);
  const MatchResult b = match_prepared(P, Q, o);
  EXPECT_GT(b.limb_agree, 0);
  EXPECT_EQ(b.limb_disagree, 0);
  EXPECT_FALSE(b.sides_undecided);
  // Without the bends either, the sides rest on the ICD alone.
  std::fill(Q.limb_bend.begin(), Q.limb_bend.end(), 0.0);
  const MatchResult u = match_prepared(P, Q, o);
  ASSERT_FALSE(u.matches.empty());
  EXPECT_EQ(u.orientation_agree, 0);
  EXPECT_TRUE(u.sides_undecided);
  EXPECT_TRUE(std::any_of(u.messages.begin(), u.messages.end(),
                          [](const std::string& m) { return m.find("left and right are uncertain") == 0; }));
}
