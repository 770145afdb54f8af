// The spatial test's rotation distortion (thesis 3.4.1), computed from singular values only,
// against the explicit polar decomposition.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <random>

#include "search/pruning_tests.h"

using symcorr::detail::rotation_distortion;

namespace {

// ||A − U Vᵀ||_F with A = Y X⁺, by a full SVD.
double reference_distortion(const Eigen::Matrix3Xd& X, const Eigen::Matrix3Xd& Y) {
  const Eigen::Matrix3d A = (Y * X.transpose()) * (X * X.transpose()).inverse();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return (A - svd.matrixU() * svd.matrixV().transpose()).norm();
}

Eigen::Matrix3Xd random_columns(std::mt19937& rng, int cols) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix3Xd X(3, cols);
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < 3; ++r) X(r, c) = n(rng);
  return X;
}

}  // namespace

TEST(RotationDistortionTest, rotations_and_reflections_have_none) {
  std::mt19937 rng(7);
  const Eigen::Matrix3Xd X = random_columns(rng, 3);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();  // a mirror
  for (const Eigen::Matrix3d& T : {R, Eigen::Matrix3d(R * M)}) {
    bool ok = false;
    EXPECT_NEAR(rotation_distortion(X, T * X, ok), 0.0, 1e-6);
    EXPECT_TRUE(ok);
  }
}

TEST(RotationDistortionTest, equals_the_polar_decomposition) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int cols = 3 + trial % 4;  // 3 columns (exact map) and least squares
    const Eigen::Matrix3Xd X = random_columns(rng, cols), Y = random_columns(rng, cols);
    bool ok = false;
    const double rd = rotation_distortion(X, Y, ok);
    if (!ok) continue;
    EXPECT_NEAR(rd, reference_distortion(X, Y), 1e-6 * (1.0 + rd)) << "trial " << trial;
  }
}

TEST(RotationDistortionTest, scaling_is_measured_and_degenerate_frames_refused) {
  std::mt19937 rng(3);
  const Eigen::Matrix3Xd X = random_columns(rng, 3);
  bool ok = false;
  // A uniform scale by 2: singular values 2, distortion sqrt(3).
  EXPECT_NEAR(rotation_distortion(X, 2.0 * X, ok), std::sqrt(3.0), 1e-9);
  EXPECT_TRUE(ok);
  Eigen::Matrix3Xd flat = X;
  flat.row(2).setZero();  // coplanar columns: no 3-D map
  rotation_distortion(flat, X, ok);
  EXPECT_FALSE(ok);
}

TEST(RotationDistortionTest, bounded_decision_agrees_with_the_value) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> scale(0.1, 3.0);
  int decided = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Matrix3Xd X = random_columns(rng, 3), Y = random_columns(rng, 3);
    Y *= scale(rng);
    bool ok = false;
    const double rd = rotation_distortion(X, Y, ok);
    if (!ok) continue;
    const Eigen::Matrix3d A = Y * X.inverse();
    for (double tol : {0.5, 1.5, 2.5, 4.0}) {
      if (std::abs(rd - tol) < 1e-9) continue;
      EXPECT_EQ(symcorr::detail::polar_distortion_at_most(A, tol), rd <= tol) << "trial " << trial << " tol " << tol;
      ++decided;
    }
  }
  EXPECT_GT(decided, 4000);
}
