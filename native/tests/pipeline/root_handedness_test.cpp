// Chirality of the limbs' roots (PreparedShape::root_handedness) and its use by the orientation
// test when a canonical form is undecided (SearchOptions::orientation_roots_when_undecided).
#include <gtest/gtest.h>

#include <cmath>

#include "symcorr/pipeline/match.h"
#include "symcorr/search/correspondence_search.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

namespace {

const PreparedShape& quadruped() {
  static const PreparedShape p = prepare_shape(make_quadruped(), MatchOptions::for_mode(MatchMode::Thesis).prepare);
  return p;
}

// The quadruped mirrored left/right (y -> -y, winding reversed: still outward-facing). It occupies
// the same space, so the orientation-preserving correspondence pairs features at the same place.
const PreparedShape& mirrored_quadruped() {
  static const PreparedShape p = [] {
    TriangleMesh m = make_quadruped();
    m.V.col(1) = -m.V.col(1);
    m.F.col(1).swap(m.F.col(2));
    return prepare_shape(m, MatchOptions::for_mode(MatchMode::Thesis).prepare);
  }();
  return p;
}

Eigen::RowVector3d position(const PreparedShape& S, int f) { return S.skeleton.positions.row(S.features[f].node); }

// Each feature of P with the feature of Q nearest to its position (flip_y: to its mirror image).
std::vector<std::pair<int, int>> by_position(const PreparedShape& P, const PreparedShape& Q, bool flip_y) {
  std::vector<std::pair<int, int>> out;
  for (int f = 0; f < P.n_features(); ++f) {
    Eigen::RowVector3d x = position(P, f);
    if (flip_y) x[1] = -x[1];
    int best = -1;
    double d = 1e300;
    for (int g = 0; g < Q.n_features(); ++g)
      if ((position(Q, g) - x).norm() < d) {
        d = (position(Q, g) - x).norm();
        best = g;
      }
    if (d < 0.05) out.push_back({f, best});
  }
  return out;
}

// The shape as if its canonical form had not been decided: no canonical handedness.
PreparedShape undecided(const PreparedShape& S) {
  PreparedShape U = S;
  U.canonical_form_decided = false;
  std::fill(U.handedness.begin(), U.handedness.end(), 0.0);
  return U;
}

int orientation_failures(const PreparedShape& P, const PreparedShape& Q, const std::vector<std::pair<int, int>>& pairs,
                         bool roots) {
  SearchOptions o = MatchOptions::for_mode(MatchMode::Thesis).search;
  o.orientation_roots_when_undecided = roots;
  int n = 0;
  for (const auto& v : explain_correspondence(P, Q, pairs, o)) n += v.failed_test == static_cast<int>(PruneTest::Orientation);
  return n;
}

}  // namespace

TEST(RootHandednessTest, is_antisymmetric_and_flips_where_left_and_right_swap) {
  const PreparedShape& P = quadruped();
  const PreparedShape& Q = mirrored_quadruped();
  ASSERT_TRUE(P.canonical_form_decided);
  const int F = P.n_features();
  ASSERT_EQ(P.root_handedness.size(), static_cast<size_t>(F) * F * F);
  for (int a = 0; a < F; ++a)
    for (int b = 0; b < F; ++b)
      for (int c = 0; c < F; ++c) {
        EXPECT_EQ(P.root_hand(b, a, c), -P.root_hand(a, b, c));  // odd permutation
        EXPECT_EQ(P.root_hand(b, c, a), P.root_hand(a, b, c));   // even permutation
      }
  // Confident triples of the mirror image: at the same place (left and right kept) every one
  // agrees; at the mirrored place (left and right swapped) every one disagrees.
  for (const bool swap : {false, true}) {
    std::vector<int> q_of(F, -1);
    for (const auto& [p, q] : by_position(P, Q, swap)) q_of[p] = q;
    int confident = 0, flipped = 0;
    for (int a = 0; a < F; ++a)
      for (int b = a + 1; b < F; ++b)
        for (int c = b + 1; c < F; ++c) {
          const double h = P.root_hand(a, b, c);
          if (q_of[a] < 0 || q_of[b] < 0 || q_of[c] < 0 || std::abs(h) < 1.0) continue;
          const double hq = Q.root_hand(q_of[a], q_of[b], q_of[c]);
          if (std::abs(hq) < 1.0) continue;
          ++confident;
          flipped += (h > 0) != (hq > 0);
        }
    EXPECT_GE(confident, 6) << "swap " << swap;
    EXPECT_EQ(flipped, swap ? confident : 0) << "swap " << swap;
  }
}

TEST(RootHandednessTest, decides_the_orientation_test_when_a_canonical_form_is_undecided) {
  const PreparedShape P = undecided(quadruped());
  const PreparedShape& Q = mirrored_quadruped();
  // Matching the mirrored quadruped to the same place keeps left and right (orientation-preserving);
  // matching each feature to its mirror image's place reverses them.
  const auto keep = by_position(quadruped(), Q, false);
  const auto swap = by_position(quadruped(), Q, true);
  ASSERT_GE(swap.size(), 6u);
  EXPECT_EQ(orientation_failures(P, Q, keep, true), 0);
  EXPECT_GE(orientation_failures(P, Q, swap, true), 1);
  // Without the fallback the test is silent on this pair.
  EXPECT_EQ(orientation_failures(P, Q, swap, false), 0);
  // Both forms decided: the canonical handedness decides, the fallback is not used.
  EXPECT_GE(orientation_failures(quadruped(), Q, swap, true), 1);
  EXPECT_EQ(orientation_failures(quadruped(), Q, keep, true), 0);
}
