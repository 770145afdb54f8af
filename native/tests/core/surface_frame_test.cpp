// The surface's own frame: rotated, moved and scaled copies get the same local coordinates.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "symcorr/core/surface_frame.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/extract_skeleton.h"

namespace symcorr {
namespace {

/// A generated quadruped bent out of its mirror symmetry (x += 0.15 y², z += 0.1 x y), so that its
/// third moments decide every axis of the frame.
TriangleMesh asymmetric_quadruped() {
  ShapeOptions o;
  o.voxel_size = 0.035;
  TriangleMesh m = make_quadruped(o);
  for (int v = 0; v < m.n_vertices(); ++v) {
    const double x = m.V(v, 0), y = m.V(v, 1);
    m.V(v, 0) += 0.15 * y * y;
    m.V(v, 2) += 0.1 * x * y;
  }
  return m;
}

Eigen::Matrix3d rotation(double a, double b, double c) {
  return (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(c, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(SurfaceFrameTest, is_a_right_handed_principal_frame) {
  const TriangleMesh m = asymmetric_quadruped();
  const SurfaceFrame f = surface_frame(m);
  EXPECT_NEAR(f.axes.determinant(), 1.0, 1e-12);
  EXPECT_LT((f.axes.transpose() * f.axes - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GE(f.moments[0], f.moments[1]);
  EXPECT_GE(f.moments[1], f.moments[2]);
  // The centroid is the origin of the local coordinates: their area-weighted mean vanishes.
  const Eigen::MatrixXd L = f.to_local(m.V);
  const Eigen::VectorXd A = vertex_areas(m);
  const Eigen::RowVector3d mean = (A.asDiagonal() * L).colwise().sum() / A.sum();
  EXPECT_LT(mean.norm(), 1e-3 * bounding_box_diagonal(m));
  EXPECT_LT((f.to_world(L) - m.V).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SurfaceFrameTest, rotated_moved_and_scaled_copies_get_the_same_local_coordinates) {
  const TriangleMesh m = asymmetric_quadruped();
  const Eigen::MatrixXd ref = surface_frame(m).to_local(m.V);
  const double D = bounding_box_diagonal(m);
  const double angles[][3] = {{0.3, -1.1, 2.0}, {3.0, 0.2, -0.7}, {-2.2, 1.4, 0.9}};
  const double scales[] = {1.0, 1e-4, 250.0};
  for (int k = 0; k < 3; ++k) {
    TriangleMesh c = m;
    const Eigen::Matrix3d R = rotation(angles[k][0], angles[k][1], angles[k][2]);
    c.V = ((m.V * R.transpose()) * scales[k]).rowwise() + Eigen::RowVector3d(4.0, -1.0, 0.5) * scales[k];
    const Eigen::MatrixXd L = surface_frame(c).to_local(c.V) / scales[k];
    EXPECT_LT((L - ref).cwiseAbs().maxCoeff(), 1e-9 * D) << "copy " << k;
  }
}

TEST(SurfaceFrameTest, a_mesh_without_area_gets_the_identity) {
  TriangleMesh m;
  m.V = Eigen::MatrixXd::Zero(3, 3);
  m.V(1, 0) = 1.0;
  m.V(2, 0) = 2.0;  // collinear: zero area
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  const SurfaceFrame f = surface_frame(m);
  EXPECT_TRUE(f.axes.isIdentity());
  EXPECT_NEAR(f.origin[0], 1.0, 1e-12);
}

TEST(ExtractSkeletonTest, rotated_and_scaled_copies_give_the_same_skeleton) {
  const TriangleMesh m = asymmetric_quadruped();
  const SkeletonResult ref = extract_skeleton(m);
  ASSERT_GT(ref.skeleton.n_nodes(), 10);
  const double angles[][3] = {{0.3, -1.1, 2.0}, {3.0, 0.2, -0.7}};
  const double scales[] = {3.0, 1e-6};
  for (int k = 0; k < 2; ++k) {
    TriangleMesh c = m;
    const Eigen::Matrix3d R = rotation(angles[k][0], angles[k][1], angles[k][2]);
    c.V = (m.V * R.transpose()) * scales[k];
    const SkeletonResult r = extract_skeleton(c);
    ASSERT_EQ(r.skeleton.edges, ref.skeleton.edges) << "copy " << k;
    EXPECT_EQ(r.skeleton.vertex_node, ref.skeleton.vertex_node) << "copy " << k;
    // Node positions are the reference's, rotated and scaled.
    const Eigen::MatrixXd back = (r.skeleton.positions / scales[k]) * R;
    EXPECT_LT((back - ref.skeleton.positions).cwiseAbs().maxCoeff(), 1e-6 * bounding_box_diagonal(m)) << "copy " << k;
  }
}

}  // namespace
}  // namespace symcorr
