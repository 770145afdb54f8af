#include "symcorr/dense/dense_map.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <random>

#include "helpers.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/dense/surface_map.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/transfer/landmark_map.h"

namespace symcorr {
namespace {

/// A surface point of `mesh` as a position.
Eigen::RowVector3d point_of(const TriangleMesh& mesh, const SurfaceMap& map, int q) {
  const int f = map.face[q];
  Eigen::RowVector3d p = Eigen::RowVector3d::Zero();
  for (int k = 0; k < 3; ++k) p += map.barycentric(q, k) * mesh.V.row(mesh.F(f, k));
  return p;
}

std::vector<int> spread(const TriangleMesh& m, int k) {
  return farthest_point_samples(m, k);
}

TEST(DenseMap, RefinesTheLandmarkMapAcrossResolutions) {
  // The same body contoured at two resolutions, the finer one turned in space: the truth for a
  // vertex of the coarse mesh is its own (turned) position, which lies on the fine surface.
  const TriangleMesh a = make_humanoid(test::coarse_shape());
  ShapeOptions fine = test::coarse_shape();
  fine.voxel_size = 0.025;
  TriangleMesh b = make_humanoid(fine);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1.0, 0.5).normalized()).toRotationMatrix();
  for (int v = 0; v < b.n_vertices(); ++v) b.V.row(v) = (R * b.V.row(v).transpose()).transpose();
  std::vector<std::pair<int, int>> pairs;
  for (int v : spread(a, 6)) {
    Eigen::Index w = 0;
    (b.V.rowwise() - (R * a.V.row(v).transpose()).transpose()).rowwise().squaredNorm().minCoeff(&w);
    pairs.push_back({v, static_cast<int>(w)});
  }
  DenseMapOptions o;
  o.basis_size = 60;
  o.samples = 800;
  const DenseMap map = dense_map(a, b, pairs, o);
  ASSERT_EQ(static_cast<int>(map.to_target.face.size()), a.n_vertices());
  ASSERT_EQ(static_cast<int>(map.to_source.face.size()), b.n_vertices());
  const LandmarkMaps coarse_map = landmark_vertex_maps(a, b, pairs);
  double refined = 0.0, landmark = 0.0;
  int close = 0;
  for (int v = 0; v < a.n_vertices(); ++v) {
    const Eigen::RowVector3d truth = (R * a.V.row(v).transpose()).transpose();
    const double e = (point_of(b, map.to_target, v) - truth).norm();
    refined += e;
    landmark += (b.V.row(coarse_map.to_target.source_vertex[v]) - truth).norm();
    close += e < 0.05;  // body height 1.8
    EXPECT_NEAR(map.to_target.barycentric.row(v).sum(), 1.0, 1e-9);
    EXPECT_GE(map.to_target.barycentric.row(v).minCoeff(), 0.0);
  }
  refined /= a.n_vertices();
  landmark /= a.n_vertices();
  EXPECT_GT(close, 0.95 * a.n_vertices());
  EXPECT_LT(refined, 0.7 * landmark) << "landmark map " << landmark;
  EXPECT_LT(refined, 0.015);
}

TEST(DenseMap, KeepsTheMirrorSideOfItsLandmarks) {
  // Landmarks paired with their mirror images (x -> -x): the refined map must stay mirrored,
  // never trade the side the correspondence decided for the (equally good) unmirrored map.
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  std::vector<std::pair<int, int>> pairs;
  for (int v : spread(m, 8)) pairs.push_back({v, test::mirror_vertex(m, v)});
  DenseMapOptions o;
  o.basis_size = 60;
  o.samples = 800;
  const DenseMap map = dense_map(m, m, pairs, o);
  const auto [wrong_side, off_midplane] =
      test::same_side_counts(m, [&](int v) { return point_of(m, map.to_target, v).x(); });
  ASSERT_GT(off_midplane, 100);
  EXPECT_LT(wrong_side, 0.02 * off_midplane);
}

TEST(DenseMap, BadInput) {
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  EXPECT_THROW(dense_map(m, m, {{0, 0}, {1, 1}}), InvalidInputError);
  DenseMapOptions o;
  o.basis_size = m.n_vertices();
  EXPECT_THROW(dense_map(m, m, {{0, 0}, {10, 10}, {20, 20}}, o), InvalidInputError);
  o = DenseMapOptions{};
  o.start_size = o.basis_size + 1;
  EXPECT_THROW(dense_map(m, m, {{0, 0}, {10, 10}, {20, 20}}, o), InvalidInputError);
  o = DenseMapOptions{};
  o.samples = 3;
  EXPECT_THROW(dense_map(m, m, {{0, 0}, {10, 10}, {20, 20}}, o), InvalidInputError);
}

TEST(SurfaceMap, ProjectionRecoversPointsInsideFaces) {
  // With the vertex positions as the embedding, a point inside a face projects onto that face
  // with its own barycentric weights, from any start vertex on the same body part.
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  const int nq = 50;
  Eigen::MatrixXd query(nq, 3);
  std::vector<int> faces(nq), start(nq);
  const Eigen::Vector3d w(0.2, 0.3, 0.5);
  for (int q = 0; q < nq; ++q) {
    faces[q] = (q * 97) % m.n_faces();
    query.row(q).setZero();
    for (int k = 0; k < 3; ++k) query.row(q) += w[k] * m.V.row(m.F(faces[q], k));
    start[q] = m.F(faces[q], 0);
  }
  const Eigen::MatrixXd embedding = m.V;
  const SurfaceMap map = project_to_surface(m, embedding, query, start);
  for (int q = 0; q < nq; ++q) {
    EXPECT_LT((point_of(m, map, q) - query.row(q)).norm(), 1e-9) << q;
  }
}

TEST(SurfaceMap, ProjectionOntoOneTriangleIsTheClosestPoint) {
  // One triangle, queries all around it (inside, beyond each edge, beyond each corner, off the
  // plane): the image must be the triangle's closest point, checked against a fine grid of it.
  TriangleMesh tri;
  tri.V.resize(3, 3);
  tri.V << 0, 0, 0, 1, 0, 0, 0.3, 0.8, 0;
  tri.F.resize(1, 3);
  tri.F << 0, 1, 2;
  const Eigen::MatrixXd embedding = tri.V;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-0.8, 1.8);
  const int nq = 200;
  Eigen::MatrixXd query(nq, 3);
  for (int q = 0; q < nq; ++q) query.row(q) << uni(rng), uni(rng), 0.5 * uni(rng);
  const SurfaceMap map = project_to_surface(tri, embedding, query, std::vector<int>(nq, 0), 1);
  for (int q = 0; q < nq; ++q) {
    ASSERT_EQ(map.face[q], 0);
    const Eigen::RowVector3d got = point_of(tri, map, q);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; i + j <= 200; ++j) {
        const Eigen::RowVector3d p = tri.V.row(0) + (i / 200.0) * (tri.V.row(1) - tri.V.row(0)) +
                                     (j / 200.0) * (tri.V.row(2) - tri.V.row(0));
        best = std::min(best, (p - query.row(q)).norm());
      }
    EXPECT_LE((got - query.row(q)).norm(), best + 1e-9) << q;
    EXPECT_GE(map.barycentric.row(q).minCoeff(), 0.0);
    EXPECT_NEAR(map.barycentric.row(q).sum(), 1.0, 1e-12);
  }
}

TEST(SurfaceMap, ProjectionDoesNotDependOnTheThreadCount) {
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  const Eigen::MatrixXd embedding = m.V;
  Eigen::MatrixXd query = m.V;
  query.col(0).array() += 0.01;  // off the surface a little
  std::vector<int> start(static_cast<size_t>(m.n_vertices()));
  for (int v = 0; v < m.n_vertices(); ++v) start[v] = (v * 7) % m.n_vertices();  // scattered starts
  const SurfaceMap one = project_to_surface(m, embedding, query, start, 1);
  const SurfaceMap two = project_to_surface(m, embedding, query, start, 2);
  const SurfaceMap three = project_to_surface(m, embedding, query, start, 3);
  EXPECT_EQ(one.face, two.face);
  EXPECT_EQ(one.face, three.face);
  EXPECT_EQ(one.barycentric, two.barycentric);
  EXPECT_EQ(one.vertex, three.vertex);
}

TEST(DenseMap, SameInputSameMap) {
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  std::vector<std::pair<int, int>> pairs;
  for (int v : spread(m, 6)) pairs.push_back({v, v});
  DenseMapOptions o;
  o.basis_size = 40;
  o.samples = 500;
  const DenseMap a = dense_map(m, m, pairs, o), b = dense_map(m, m, pairs, o);
  EXPECT_EQ(a.to_target.face, b.to_target.face);
  EXPECT_EQ(a.to_target.barycentric, b.to_target.barycentric);
  EXPECT_EQ(a.functional_map, b.functional_map);
}

TEST(SurfaceMap, FarthestPointSamplesDoNotDependOnPlacement) {
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  TriangleMesh moved = m;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int v = 0; v < m.n_vertices(); ++v) moved.V.row(v) = (3.0 * R * m.V.row(v).transpose()).transpose() + Eigen::RowVector3d(5, -2, 1);
  const std::vector<int> a = farthest_point_samples(m, 40), b = farthest_point_samples(moved, 40);
  ASSERT_EQ(a.size(), 40u);
  EXPECT_EQ(a, b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
  // Each vertex's nearest sample is a sample of its own (a sample is nearest itself).
  const std::vector<int> owner = nearest_sample(m, a);
  for (size_t s = 0; s < a.size(); ++s) EXPECT_EQ(owner[a[s]], static_cast<int>(s));
}

}  // namespace
}  // namespace symcorr

namespace symcorr {
namespace {

/// Landmark pairs of a mesh with itself: a few spread vertices.
std::vector<std::pair<int, int>> self_pairs(const TriangleMesh& m, int k) {
  std::vector<std::pair<int, int>> pairs;
  for (int v : farthest_point_samples(m, k)) pairs.push_back({v, v});
  return pairs;
}

DenseMapOptions small_map() {
  DenseMapOptions o;
  o.basis_size = 30;
  o.samples = 300;
  return o;
}

TEST(DenseMapInput, OpenMultiComponentAndDegenerateMeshesGiveAMapOrAClearError) {
  // Two bodies in one mesh, one of them with holes, plus degenerate faces and an unused vertex.
  const TriangleMesh body = make_humanoid(test::coarse_shape());
  TriangleMesh other = make_quadruped(test::coarse_shape());
  other.V.col(0).array() += 3.0;
  other = remove_faces(other, [](int f) { return f % 97 == 0; });
  TriangleMesh m = merge_meshes({body, other});
  const int nv = m.n_vertices();
  m.V.conservativeResize(nv + 1, 3);
  m.V.row(nv) << 10, 10, 10;  // referenced by no face
  m.F.conservativeResize(m.n_faces() + 2, 3);
  m.F.row(m.n_faces() - 2) << 0, 0, 1;  // repeated index
  m.F.row(m.n_faces() - 1) << 2, 3, 2;
  const DenseMap map = dense_map(m, m, self_pairs(body, 6), small_map());
  ASSERT_EQ(static_cast<int>(map.to_target.face.size()), m.n_vertices());
  int mapped = 0;
  for (int v = 0; v < body.n_vertices(); ++v) mapped += map.to_target.face[v] >= 0;
  EXPECT_GT(mapped, 0.99 * body.n_vertices());
  EXPECT_EQ(map.to_target.face[nv], -1);  // the unused vertex has no image
}

TEST(DenseMapInput, NonManifoldMeshIsItsOwnProxy) {
  // Two bodies glued at one vertex (a non-manifold vertex): the decimation refuses it, so the
  // mesh is used as it is, even above the proxy size.
  TriangleMesh a = make_humanoid(test::coarse_shape()), b = a;
  b.V.col(0).array() += 2.0;
  TriangleMesh m = merge_meshes({a, b});
  const int shift = a.n_vertices();
  for (int f = 0; f < b.n_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(a.n_faces() + f, k) == shift) m.F(a.n_faces() + f, k) = 0;  // b's vertex 0 is a's vertex 0
  DenseShapeOptions o;
  o.basis_size = 30;
  o.proxy_vertices = 500;
  const DenseShape s = prepare_dense_shape(m, o);
  EXPECT_FALSE(s.decimated);
  EXPECT_EQ(s.proxy.n_vertices(), m.n_vertices());
}

TEST(DenseMapInput, BadMeshesAreClearErrors) {
  TriangleMesh nan = make_humanoid(test::coarse_shape());
  nan.V(5, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(dense_map(nan, nan, self_pairs(make_humanoid(test::coarse_shape()), 4), small_map()), InvalidInputError);
  TriangleMesh tiny;
  tiny.V.resize(4, 3);
  tiny.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  tiny.F.resize(4, 3);
  tiny.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  EXPECT_THROW(dense_map(tiny, tiny, {{0, 0}, {1, 1}, {2, 2}}, small_map()), InvalidInputError);  // 4 vertices < basis
  TriangleMesh flat = make_humanoid(test::coarse_shape());
  flat.V.setZero();
  EXPECT_THROW(dense_map(flat, flat, {{0, 0}, {1, 1}, {2, 2}}, small_map()), InvalidInputError);
}

}  // namespace
}  // namespace symcorr
