#include "symcorr/dense/laplace_basis.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "symcorr/core/exceptions.h"
#include "symcorr/shapes/primitives.h"

namespace symcorr {
namespace {

TEST(LaplaceBasis, SphereSpectrumAndOrthonormality) {
  // On a sphere of area 1 (R² = 1/4π) the eigenvalues are l(l+1)/R² = 4π·l(l+1), with
  // multiplicity 2l + 1: 0, then 8π three times, then 24π five times.
  const TriangleMesh sphere = make_icosphere(4, 2.5);
  LaplaceBasisOptions o;
  o.count = 9;
  const LaplaceBasis b = laplace_basis(sphere, o);
  ASSERT_EQ(b.count(), 9);
  EXPECT_NEAR(b.eigenvalues[0], 0.0, 1e-6);
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(b.eigenvalues[i], 8.0 * M_PI, 0.01 * 8.0 * M_PI) << i;
  for (int i = 4; i <= 8; ++i) EXPECT_NEAR(b.eigenvalues[i], 24.0 * M_PI, 0.01 * 24.0 * M_PI) << i;
  const Eigen::MatrixXd gram = b.eigenvectors.transpose() * b.mass.asDiagonal() * b.eigenvectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(9, 9)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(b.mass.sum(), 1.0, 1e-9);  // unit-area copy
}

TEST(LaplaceBasis, SameSpectrumForScaledRotatedCopy) {
  const TriangleMesh sphere = make_icosphere(3);
  TriangleMesh copy = sphere;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (int v = 0; v < copy.n_vertices(); ++v) copy.V.row(v) = (1e4 * R * sphere.V.row(v).transpose()).transpose();
  LaplaceBasisOptions o;
  o.count = 12;
  const LaplaceBasis a = laplace_basis(sphere, o), b = laplace_basis(copy, o);
  EXPECT_LT((a.eigenvalues - b.eigenvalues).cwiseAbs().maxCoeff(), 1e-6 * a.eigenvalues.maxCoeff());
}

TEST(LaplaceBasis, Deterministic) {
  const TriangleMesh sphere = make_icosphere(3);
  LaplaceBasisOptions o;
  o.count = 10;
  const LaplaceBasis a = laplace_basis(sphere, o), b = laplace_basis(sphere, o);
  EXPECT_EQ(a.eigenvectors, b.eigenvectors);
}

TEST(LaplaceBasis, BadInput) {
  const TriangleMesh sphere = make_icosphere(1);  // 42 vertices
  LaplaceBasisOptions o;
  o.count = 42;
  EXPECT_THROW(laplace_basis(sphere, o), InvalidInputError);
  o.count = 0;
  EXPECT_THROW(laplace_basis(sphere, o), InvalidInputError);
  EXPECT_THROW(laplace_basis(TriangleMesh{}, {}), InvalidInputError);
  TriangleMesh nan = sphere;
  nan.V(3, 1) = std::nan("");
  o.count = 5;
  EXPECT_THROW(laplace_basis(nan, o), InvalidInputError);
  TriangleMesh flat = sphere;
  flat.V.setZero();
  EXPECT_THROW(laplace_basis(flat, o), InvalidInputError);
}

}  // namespace
}  // namespace symcorr
