// Weighted voting (thesis 3.4.2) and its distance-profile factor: with equal ICDs, a quadruped's
// correspondence turned by 180° (front paws on hind paws) gets less weight than the right one.
#include "symcorr/voting/weighted_voting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "symcorr/core/exceptions.h"
#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

namespace {

const PreparedShape& quadruped() {
  static const PreparedShape p = prepare_shape(make_quadruped(), MatchOptions::for_mode(MatchMode::Thesis).prepare);
  return p;
}

// End feature of `P` whose surface vertex is nearest to `x`.
int end_near(const TriangleMesh& m, const PreparedShape& P, const Eigen::Vector3d& x) {
  int best = -1;
  double bd = 1e300;
  for (int f = 0; f < P.n_features(); ++f) {
    if (P.features[f].kind != NodeKind::End) continue;
    const double d = (m.V.row(P.features[f].surface_vertex).transpose() - x).norm();
    if (d < bd) bd = d, best = f;
  }
  return best;
}

}  // namespace

TEST(WeightedVotingTest, profiles_outvote_a_turned_family_with_equal_icd) {
  const TriangleMesh mesh = make_quadruped();
  const PreparedShape& P = quadruped();
  ASSERT_EQ(P.distance_profile.rows(), P.n_features());
  const int fl = end_near(mesh, P, {0.47, 0.2, 0}), fr = end_near(mesh, P, {0.47, -0.2, 0});
  const int hl = end_near(mesh, P, {-0.43, 0.2, 0}), hr = end_near(mesh, P, {-0.43, -0.2, 0});
  ASSERT_TRUE(fl >= 0 && fr >= 0 && hl >= 0 && hr >= 0);
  ASSERT_EQ(std::set<int>({fl, fr, hl, hr}).size(), 4u);
  Candidate right{{{fl, fl}, {fr, fr}, {hl, hl}, {hr, hr}}, 0.02};
  Candidate turned{{{fl, hr}, {fr, hl}, {hl, fr}, {hr, fl}}, 0.02};  // a proper 180° rotation
  const std::vector<Candidate> cands{right, turned};
  const Eigen::MatrixXd D = profile_dissimilarity(P.distance_profile, P.distance_profile);
  const int F = P.n_features();
  VotingOptions o;
  const VotingResult with = weighted_voting(cands, F, F, o, &D);
  ASSERT_EQ(with.weight.size(), 2u);
  const double turned_mean = (D(fl, hr) + D(fr, hl) + D(hl, fr) + D(hr, fl)) / 4;
  EXPECT_GT(turned_mean, 0.005);
  EXPECT_NEAR(with.weight[1] / with.weight[0], std::exp(-turned_mean / o.profile_scale), 1e-12);
  EXPECT_GT(with.votes(fl, fl), 2.0 * with.votes(fl, hr));
  // Off (scale 0), without the matrix, or in electors mode: the thesis's weights, a tie.
  VotingOptions off = o;
  off.profile_scale = 0;
  for (const VotingResult& v : {weighted_voting(cands, F, F, off, &D), weighted_voting(cands, F, F, o)})
    EXPECT_DOUBLE_EQ(v.weight[0], v.weight[1]);
  VotingOptions electors = o;
  electors.weighted = false;
  const VotingResult e = weighted_voting(cands, F, F, electors, &D);
  EXPECT_EQ(e.weight[0], 1.0);
  EXPECT_EQ(e.weight[1], 1.0);
  // A matrix of the wrong size is an error, not a read out of bounds.
  const Eigen::MatrixXd small = Eigen::MatrixXd::Zero(F - 1, F);
  EXPECT_THROW(weighted_voting(cands, F, F, o, &small), InvalidInputError);
}

TEST(WeightedVotingTest, short_candidates_do_not_vote_and_weights_follow_icd) {
  const std::vector<Candidate> cands{{{{0, 0}, {1, 1}, {2, 2}}, 0.01}, {{{0, 1}, {1, 0}, {2, 2}}, 0.03},
                                     {{{0, 2}}, 0.0}};
  VotingOptions o;
  o.profile_scale = 0;
  const VotingResult v = weighted_voting(cands, 3, 3, o);
  ASSERT_EQ(v.electors, (std::vector<int>{0, 1}));  // one pair < 0.7 × three
  EXPECT_GT(v.weight[0], v.weight[1]);
  // w = (ICD + ε)^−power, ε = icd_epsilon × the median voter ICD.
  const double eps = o.icd_epsilon * v.median_icd;
  for (double power : {1.0, 1.5, 3.0}) {
    VotingOptions p = o;
    p.icd_power = power;
    const VotingResult r = weighted_voting(cands, 3, 3, p);
    EXPECT_NEAR(r.weight[0] / r.weight[1], std::pow((0.03 + eps) / (0.01 + eps), power), 1e-9);
  }
  EXPECT_EQ(v.votes(0, 2), 0.0);
  EXPECT_NEAR(v.votes(2, 2), v.weight[0] + v.weight[1], 1e-12);
}
