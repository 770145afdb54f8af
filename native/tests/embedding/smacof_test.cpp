// Tests of least-squares MDS by SMACOF (symcorr/embedding/smacof.h).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/embedding/smacof.h"

namespace symcorr {
namespace {

Eigen::MatrixXd pairwise_distances(const Eigen::MatrixXd& p) {
  const Eigen::Index n = p.rows();
  Eigen::MatrixXd d(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) d(i, j) = (p.row(i) - p.row(j)).norm();
  return d;
}

/// n points uniformly in [-1, 1]^dim, fixed seed (std::mt19937 output is
/// specified by the standard; the mapping to doubles is done by hand so the
/// set is the same on every standard library).
Eigen::MatrixXd random_points(int n, int dim, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::MatrixXd p(n, dim);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < dim; ++c) p(i, c) = 2.0 * (static_cast<double>(rng()) / 4294967295.0) - 1.0;
  return p;
}

/// Graph distances of a tree (a star with arms of 3, 5 and 7 unit edges, plus a
/// side branch): not Euclidean, so SMACOF has real work to do.
Eigen::MatrixXd tree_distances() {
  // Nodes: 0 = centre; arms 1..3, 4..8, 9..15; side branch 16..17 off node 6.
  std::vector<std::vector<int>> adj(18);
  auto link = [&](int a, int b) {
    adj[a].push_back(b);
    adj[b].push_back(a);
  };
  int prev = 0;
  for (int v = 1; v <= 3; ++v) link(prev, v), prev = v;
  prev = 0;
  for (int v = 4; v <= 8; ++v) link(prev, v), prev = v;
  prev = 0;
  for (int v = 9; v <= 15; ++v) link(prev, v), prev = v;
  link(6, 16);
  link(16, 17);
  const int n = 18;
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(n, n, -1);
  for (int s = 0; s < n; ++s) {  // BFS, unit edges
    std::vector<int> q{s};
    d(s, s) = 0;
    for (size_t h = 0; h < q.size(); ++h)
      for (int b : adj[q[h]])
        if (d(s, b) < 0) {
          d(s, b) = d(s, q[h]) + 1;
          q.push_back(b);
        }
  }
  return d;
}

double max_distance_error(const Eigen::MatrixXd& points, const Eigen::MatrixXd& delta) {
  return (pairwise_distances(points) - delta).cwiseAbs().maxCoeff();
}

TEST(SmacofTest, recovers_random_3d_point_configuration) {
  const Eigen::MatrixXd p = random_points(40, 3, 12345u);
  const Eigen::MatrixXd delta = pairwise_distances(p);
  const SmacofResult r = smacof(delta);
  ASSERT_EQ(r.points.rows(), 40);
  ASSERT_EQ(r.points.cols(), 3);
  EXPECT_LT(r.normalized_stress, 1e-6);
  EXPECT_LT(max_distance_error(r.points, delta), 1e-4);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.points.colwise().mean().norm(), 0.0, 1e-12);
}

TEST(SmacofTest, recovers_planar_point_configuration) {
  // A 6×5 grid in a tilted plane of R³, embedded in 2D.
  Eigen::MatrixXd p(30, 3);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j) p.row(i * 5 + j) << i * 0.7, j * 0.4, 0.3 * i + 0.2 * j;
  const Eigen::MatrixXd delta = pairwise_distances(p);
  SmacofOptions o;
  o.dimensions = 2;
  const SmacofResult r = smacof(delta, o);
  ASSERT_EQ(r.points.cols(), 2);
  EXPECT_LT(r.normalized_stress, 1e-6);
  EXPECT_LT(max_distance_error(r.points, delta), 1e-4);
}

TEST(SmacofTest, classical_scaling_alone_is_exact_for_euclidean_input) {
  const Eigen::MatrixXd p = random_points(25, 3, 777u);
  const Eigen::MatrixXd delta = pairwise_distances(p);
  const Eigen::MatrixXd x = classical_scaling(delta, 3);
  EXPECT_LT(max_distance_error(x, delta), 1e-9);
  SmacofOptions o;
  o.max_iterations = 0;  // the start configuration only
  const SmacofResult r = smacof(delta, o);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LT(r.normalized_stress, 1e-20);
  // A 2D point set asked for 3 dimensions: the third column is zero.
  const Eigen::MatrixXd q = random_points(12, 2, 99u);
  const Eigen::MatrixXd x2 = classical_scaling(pairwise_distances(q), 3);
  EXPECT_LT(max_distance_error(x2, pairwise_distances(q)), 1e-9);
  EXPECT_LT(x2.col(2).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SmacofTest, lanczos_and_dense_classical_scaling_agree) {
  const Eigen::MatrixXd p = random_points(80, 3, 4242u);
  const Eigen::MatrixXd delta = pairwise_distances(p);
  const Eigen::MatrixXd dense = classical_scaling(delta, 3, 1000);
  const Eigen::MatrixXd lanczos = classical_scaling(delta, 3, 10);
  EXPECT_LT(max_distance_error(lanczos, delta), 1e-8);
  // Distinct eigenvalues and the same sign rule: the same configuration.
  EXPECT_LT((dense - lanczos).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(SmacofTest, stress_never_increases) {
  const Eigen::MatrixXd delta = tree_distances();
  SmacofOptions o;
  o.record_history = true;
  o.relative_tolerance = 0.0;
  o.max_iterations = 300;
  // From classical scaling and from a poor given start (more descent to watch).
  for (int start = 0; start < 2; ++start) {
    if (start == 1) {
      o.init = SmacofInit::Given;
      o.initial_points = random_points(static_cast<int>(delta.rows()), 3, 5u);
    }
    const SmacofResult r = smacof(delta, o);
    ASSERT_GE(r.stress_history.size(), 10u) << start;
    EXPECT_EQ(static_cast<int>(r.stress_history.size()), r.iterations + 1);
    for (size_t i = 1; i < r.stress_history.size(); ++i)
      EXPECT_LE(r.stress_history[i], r.stress_history[i - 1] * (1 + 1e-12)) << "start " << start << " iteration " << i;
    EXPECT_LT(r.stress_history.back(), r.stress_history.front()) << start;
    EXPECT_NEAR(r.stress, r.stress_history.back(), 1e-9 * r.stress_history.front());
    EXPECT_GT(r.normalized_stress, 1e-4);  // a tree metric is not Euclidean
    EXPECT_LT(r.normalized_stress, 0.05);
  }
}

TEST(SmacofTest, weighted_stress_never_increases) {
  const Eigen::MatrixXd delta = tree_distances();
  const Eigen::Index n = delta.rows();
  Eigen::MatrixXd w(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) w(i, j) = i == j ? 0.0 : 1.0 / (delta(i, j) * delta(i, j));  // Sammon-like
  SmacofOptions o;
  o.record_history = true;
  o.relative_tolerance = 0.0;
  o.max_iterations = 200;
  const SmacofResult r = smacof(delta, o, &w);
  for (size_t i = 1; i < r.stress_history.size(); ++i)
    EXPECT_LE(r.stress_history[i], r.stress_history[i - 1] * (1 + 1e-12)) << i;
  EXPECT_LT(r.stress_history.back(), r.stress_history.front());
  EXPECT_NEAR(r.stress, smacof_stress(r.points, delta, &w), 1e-12 * (1 + r.stress));
}

TEST(SmacofTest, unit_weights_match_the_unweighted_transform) {
  const Eigen::MatrixXd delta = tree_distances();
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(delta.rows(), delta.cols());
  SmacofOptions o;
  o.max_iterations = 30;
  o.relative_tolerance = 0.0;
  const SmacofResult a = smacof(delta, o);
  const SmacofResult b = smacof(delta, o, &ones);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_LT((a.points - b.points).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(a.stress, b.stress, 1e-9);
}

TEST(SmacofTest, disconnected_weight_graph_uses_the_pseudo_inverse) {
  // Two Euclidean clusters whose cross pairs have weight 0: each cluster is
  // still recovered, and stress (of the weighted pairs) goes to ~0.
  const Eigen::MatrixXd p = random_points(16, 3, 31u);
  const Eigen::MatrixXd delta = pairwise_distances(p);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(16, 16);
  w.topLeftCorner(8, 8).setOnes();
  w.bottomRightCorner(8, 8).setOnes();
  SmacofOptions o;
  o.init = SmacofInit::Given;
  o.initial_points = random_points(16, 3, 32u);
  o.max_iterations = 2000;
  o.relative_tolerance = 1e-12;
  o.record_history = true;
  const SmacofResult r = smacof(delta, o, &w);
  // Non-increasing up to roundoff: this run descends to machine-precision stress (~1e-29).
  for (size_t i = 1; i < r.stress_history.size(); ++i)
    ASSERT_LE(r.stress_history[i], r.stress_history[i - 1] * (1 + 1e-12) + 1e-20 * r.stress_history[0]) << i;
  EXPECT_LT(r.normalized_stress, 1e-4);
  const Eigen::MatrixXd d = pairwise_distances(r.points);
  EXPECT_LT((d.topLeftCorner(8, 8) - delta.topLeftCorner(8, 8)).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(SmacofTest, converged_configuration_is_a_guttman_fixed_point) {
  // At a stationary point of the stress, X = B(X) X / n (unit weights).
  const Eigen::MatrixXd delta = tree_distances();
  SmacofOptions o;
  o.max_iterations = 5000;
  o.relative_tolerance = 1e-13;
  const SmacofResult r = smacof(delta, o);
  ASSERT_TRUE(r.converged);
  const Eigen::Index n = delta.rows();
  const Eigen::MatrixXd d = pairwise_distances(r.points);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (i != j && d(i, j) > 0) b(i, j) = -delta(i, j) / d(i, j);
  for (Eigen::Index i = 0; i < n; ++i) b(i, i) = -b.row(i).sum();
  const Eigen::MatrixXd x = b * r.points / static_cast<double>(n);
  EXPECT_LT((x - r.points).cwiseAbs().maxCoeff(), 1e-4 * r.points.cwiseAbs().maxCoeff());
  // And no better than a nearby perturbation.
  Eigen::MatrixXd q = r.points;
  q(3, 0) += 1e-3;
  EXPECT_GT(smacof_stress(q, delta), r.stress);
}

TEST(SmacofTest, stopping_rule_and_iteration_cap) {
  const Eigen::MatrixXd delta = tree_distances();
  SmacofOptions o;
  o.max_iterations = 3;
  o.relative_tolerance = 0.0;
  const SmacofResult capped = smacof(delta, o);
  EXPECT_EQ(capped.iterations, 3);
  EXPECT_FALSE(capped.converged);
  o.max_iterations = 10000;
  o.relative_tolerance = 1e-3;
  o.record_history = true;
  const SmacofResult loose = smacof(delta, o);
  EXPECT_TRUE(loose.converged);
  ASSERT_GE(loose.stress_history.size(), 2u);
  const size_t k = loose.stress_history.size();
  const double last_drop = (loose.stress_history[k - 2] - loose.stress_history[k - 1]) / loose.stress_history[k - 2];
  EXPECT_LT(last_drop, 1e-3);
  for (size_t i = 1; i + 1 < k; ++i)  // every earlier step dropped by at least the tolerance
    EXPECT_GE((loose.stress_history[i - 1] - loose.stress_history[i]) / loose.stress_history[i - 1], 1e-3) << i;
}

TEST(SmacofTest, tiny_inputs_are_exact) {
  const SmacofResult r0 = smacof(Eigen::MatrixXd(0, 0));
  EXPECT_EQ(r0.points.rows(), 0);
  EXPECT_EQ(r0.points.cols(), 3);
  EXPECT_EQ(r0.stress, 0.0);
  EXPECT_TRUE(r0.converged);

  const SmacofResult r1 = smacof(Eigen::MatrixXd::Zero(1, 1));
  ASSERT_EQ(r1.points.rows(), 1);
  EXPECT_EQ(r1.points.norm(), 0.0);
  EXPECT_EQ(r1.stress, 0.0);

  Eigen::MatrixXd d2(2, 2);
  d2 << 0, 2.5, 2.5, 0;
  const SmacofResult r2 = smacof(d2);
  ASSERT_EQ(r2.points.rows(), 2);
  EXPECT_NEAR((r2.points.row(0) - r2.points.row(1)).norm(), 2.5, 1e-12);
  EXPECT_NEAR(r2.points.row(0).norm(), 1.25, 1e-12);
  EXPECT_LT(r2.normalized_stress, 1e-24);
  EXPECT_NEAR(r2.points(0, 1), 0.0, 1e-12);  // on the first axis
  EXPECT_NEAR(r2.points(0, 2), 0.0, 1e-12);
}

TEST(SmacofTest, zero_distance_duplicates_are_handled) {
  Eigen::MatrixXd p = random_points(10, 3, 8u);
  p.row(3) = p.row(7);  // a duplicate point
  p.row(5) = p.row(7);  // and a triplicate
  const Eigen::MatrixXd delta = pairwise_distances(p);
  SmacofOptions o;
  o.init = SmacofInit::Given;  // start with the duplicates apart and others coincident
  o.initial_points = random_points(10, 3, 9u);
  o.initial_points.row(0) = o.initial_points.row(1);
  o.max_iterations = 1000;
  o.relative_tolerance = 1e-12;
  const SmacofResult r = smacof(delta, o);
  EXPECT_TRUE(r.points.allFinite());
  EXPECT_LT(r.normalized_stress, 1e-4);
  EXPECT_LT((r.points.row(3) - r.points.row(7)).norm(), 1e-2);
  // Classical start: duplicates coincide from the beginning (d = 0 pairs give B_ij = 0).
  const SmacofResult c = smacof(delta);
  EXPECT_TRUE(c.points.allFinite());
  EXPECT_LT(c.normalized_stress, 1e-6);
  EXPECT_LT((c.points.row(3) - c.points.row(5)).norm(), 1e-6);
  // All points equal: zero configuration, zero stress.
  const SmacofResult z = smacof(Eigen::MatrixXd::Zero(5, 5));
  EXPECT_TRUE(z.points.allFinite());
  EXPECT_EQ(z.stress, 0.0);
}

TEST(SmacofTest, invalid_inputs_throw) {
  const Eigen::MatrixXd good = tree_distances();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd bad = good;
  bad(2, 5) = bad(5, 2) = inf;
  EXPECT_THROW(smacof(bad), InvalidInputError);
  try {
    smacof(bad);
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("disconnected"), std::string::npos) << e.what();
  }
  bad = good;
  bad(1, 4) = bad(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(smacof(bad), InvalidInputError);
  bad = good;
  bad(1, 4) += 0.5;  // not symmetric
  EXPECT_THROW(smacof(bad), InvalidInputError);
  bad = good;
  bad(1, 4) = bad(4, 1) = -1;
  EXPECT_THROW(smacof(bad), InvalidInputError);
  bad = good;
  bad(3, 3) = 1;
  EXPECT_THROW(smacof(bad), InvalidInputError);
  EXPECT_THROW(smacof(Eigen::MatrixXd::Zero(3, 4)), InvalidInputError);
  EXPECT_THROW(classical_scaling(bad), InvalidInputError);

  SmacofOptions o;
  o.dimensions = 0;
  EXPECT_THROW(smacof(good, o), InvalidInputError);
  o = {};
  o.max_iterations = -1;
  EXPECT_THROW(smacof(good, o), InvalidInputError);
  o = {};
  o.relative_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(smacof(good, o), InvalidInputError);
  o = {};
  o.init = SmacofInit::Given;
  o.initial_points = Eigen::MatrixXd::Zero(good.rows(), 2);  // wrong width
  EXPECT_THROW(smacof(good, o), InvalidInputError);
  o.initial_points = Eigen::MatrixXd::Zero(good.rows(), 3);
  o.initial_points(0, 0) = inf;
  EXPECT_THROW(smacof(good, o), InvalidInputError);

  Eigen::MatrixXd w = Eigen::MatrixXd::Ones(good.rows(), good.cols());
  w(0, 1) = -1;
  EXPECT_THROW(smacof(good, {}, &w), InvalidInputError);
  w = Eigen::MatrixXd::Ones(good.rows(), good.cols());
  w(0, 1) = 2;  // not symmetric
  EXPECT_THROW(smacof(good, {}, &w), InvalidInputError);
  const Eigen::MatrixXd small = Eigen::MatrixXd::Ones(3, 3);
  EXPECT_THROW(smacof(good, {}, &small), InvalidInputError);
}

TEST(SmacofTest, deterministic) {
  const Eigen::MatrixXd delta = tree_distances();
  SmacofOptions o;
  o.max_iterations = 50;
  const SmacofResult a = smacof(delta, o);
  const SmacofResult b = smacof(delta, o);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.stress, b.stress);
  EXPECT_TRUE((a.points.array() == b.points.array()).all());
  // Lanczos path too.
  const Eigen::MatrixXd p = random_points(60, 3, 1u);
  o.dense_eigen_limit = 10;
  const SmacofResult c = smacof(pairwise_distances(p), o);
  const SmacofResult d = smacof(pairwise_distances(p), o);
  EXPECT_TRUE((c.points.array() == d.points.array()).all());
}

}  // namespace
}  // namespace symcorr
