// Geodesic distance profiles (features/distance_profile.h): a sphere's points all look alike,
// mirror images share a profile, a quadruped's front paw is told from its hind paw, and the
// profile ignores scale and unreachable components.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/point_index.h"
#include "symcorr/features/distance_profile.h"
#include "symcorr/geodesics/heat_method.h"
#include "symcorr/shapes/primitives.h"
#include "symcorr/shapes/procedural.h"

namespace symcorr {
namespace {

std::vector<int> nearest_vertices(const TriangleMesh& m, const std::vector<Eigen::Vector3d>& points) {
  const PointIndex index(m.V);
  std::vector<int> out;
  for (const auto& p : points) out.push_back(index.nearest(p));
  return out;
}

TEST(DistanceProfileTest, cumulative_and_bounded) {
  const TriangleMesh m = make_icosphere(3);
  const Eigen::MatrixXd D = HeatMethodSolver(m).distances({0, 17, 200});
  const Eigen::MatrixXd P = distance_profiles(m, D);
  ASSERT_EQ(P.rows(), 3);
  ASSERT_EQ(P.cols(), DistanceProfileOptions{}.bins);
  for (int p = 0; p < 3; ++p) {
    EXPECT_GE(P(p, 0), 0.0);
    EXPECT_LT(P(p, 0), 0.01);  // only the source's own area sits at distance 0
    for (int k = 1; k < P.cols(); ++k) EXPECT_GE(P(p, k), P(p, k - 1));
    // On a sphere the farthest point is at π/2 times the mean distance: all mass is in range.
    EXPECT_NEAR(P(p, P.cols() - 1), 1.0, 1e-9);
    // Half of the area is nearer than the mean (the distribution is symmetric about it).
    const int mid = (P.cols() - 1) / 3;  // t = 1
    EXPECT_NEAR(P(p, mid), 0.5, 0.05);
  }
}

TEST(DistanceProfileTest, sphere_points_alike_quadruped_front_and_hind_paws_differ) {
  const TriangleMesh sphere = make_icosphere(3);
  const Eigen::MatrixXd Ps = distance_profiles(sphere, HeatMethodSolver(sphere).distances({0, 17, 200}));
  const Eigen::MatrixXd Ds = profile_dissimilarity(Ps, Ps);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(Ds(a, a), 0.0);
    for (int b = 0; b < 3; ++b) EXPECT_LT(Ds(a, b), 0.01);
  }
  // Quadruped facing +x, mirror-symmetric about y = 0: soles of the four feet.
  const TriangleMesh q = make_quadruped();
  const std::vector<int> feet = nearest_vertices(
      q, {{0.47, 0.2, 0.0}, {0.47, -0.2, 0.0}, {-0.43, 0.2, 0.0}, {-0.43, -0.2, 0.0}});
  const Eigen::MatrixXd P = distance_profiles(q, HeatMethodSolver(q).distances(feet));
  const Eigen::MatrixXd D = profile_dissimilarity(P, P);
  const double mirror = std::max(D(0, 1), D(2, 3));
  const double front_hind = std::min({D(0, 2), D(0, 3), D(1, 2), D(1, 3)});
  EXPECT_LT(mirror, 0.002);
  EXPECT_GT(front_hind, 20.0 * mirror);  // measured: 4e-5 against 0.0094
  EXPECT_GT(front_hind, 0.005);
  // Symmetric in its arguments.
  EXPECT_NEAR(D(0, 2), D(2, 0), 1e-15);
}

TEST(DistanceProfileTest, scale_free_and_blind_to_unreachable_components) {
  const TriangleMesh q = make_quadruped();
  const std::vector<int> feet = nearest_vertices(q, {{0.47, 0.2, 0.0}, {-1.2, 0.0, 0.55}});
  const Eigen::MatrixXd D = HeatMethodSolver(q).distances(feet);
  const Eigen::MatrixXd P = distance_profiles(q, D);
  TriangleMesh big = q;
  big.V *= 3.0;
  const Eigen::MatrixXd P3 = distance_profiles(big, 3.0 * D);
  EXPECT_LT((P - P3).cwiseAbs().maxCoeff(), 1e-6);
  // A second, far component the features cannot reach changes nothing.
  TriangleMesh ball = make_icosphere(2, 0.3);
  ball.V.rowwise() += Eigen::RowVector3d(5, 0, 0);
  const TriangleMesh both = merge_meshes({q, ball});
  Eigen::MatrixXd D2 = Eigen::MatrixXd::Constant(both.n_vertices(), 2, std::numeric_limits<double>::infinity());
  D2.topRows(q.n_vertices()) = D;
  EXPECT_LT((distance_profiles(both, D2) - P).cwiseAbs().maxCoeff(), 1e-12);
  // A point that reaches nothing: all mass at distance 0.
  const Eigen::MatrixXd none = Eigen::MatrixXd::Constant(q.n_vertices(), 1, std::numeric_limits<double>::infinity());
  EXPECT_EQ(distance_profiles(q, none).minCoeff(), 1.0);
}

TEST(DistanceProfileTest, bad_input_is_an_error) {
  const TriangleMesh m = make_icosphere(1);
  EXPECT_THROW(distance_profiles(m, Eigen::MatrixXd::Zero(m.n_vertices() + 1, 2)), InvalidInputError);
  DistanceProfileOptions o;
  o.bins = 1;
  EXPECT_THROW(distance_profiles(m, Eigen::MatrixXd::Zero(m.n_vertices(), 2), o), InvalidInputError);
  o.bins = 8;
  o.range = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(distance_profiles(m, Eigen::MatrixXd::Zero(m.n_vertices(), 2), o), InvalidInputError);
  EXPECT_THROW(profile_dissimilarity(Eigen::MatrixXd::Zero(2, 4), Eigen::MatrixXd::Zero(2, 5)), InvalidInputError);
}

}  // namespace
}  // namespace symcorr
