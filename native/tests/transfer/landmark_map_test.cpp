#include "symcorr/transfer/landmark_map.h"

#include <gtest/gtest.h>

#include "helpers.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/shapes/procedural.h"

namespace symcorr {
namespace {

/// Vertices nearest to a few well-spread points (feet, head, hands) as landmarks.
std::vector<int> spread_vertices(const TriangleMesh& m, int k) {
  std::vector<int> picked = {0};
  Eigen::VectorXd dmin = (m.V.rowwise() - m.V.row(0)).rowwise().norm();
  while (static_cast<int>(picked.size()) < k) {
    Eigen::Index far = 0;
    dmin.maxCoeff(&far);
    picked.push_back(static_cast<int>(far));
    dmin = dmin.cwiseMin((m.V.rowwise() - m.V.row(far)).rowwise().norm());
  }
  return picked;
}

TEST(LandmarkMap, IdenticalMeshesMapVerticesToThemselves) {
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  std::vector<std::pair<int, int>> pairs;
  for (int v : spread_vertices(m, 8)) pairs.push_back({v, v});
  const LandmarkMap map = landmark_vertex_map(m, m, pairs);
  ASSERT_EQ(map.source_vertex.size(), m.V.rows());
  int exact = 0;
  double worst = 0.0;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    exact += map.source_vertex[v] == v;
    worst = std::max(worst, (m.V.row(map.source_vertex[v]) - m.V.row(v)).norm());
  }
  EXPECT_GT(exact, 0.95 * m.V.rows());
  EXPECT_LT(worst, 0.1);  // body height 1.8
}

TEST(LandmarkMap, MirroredLandmarksMapLeftToRight) {
  // Landmarks paired with their mirror images (x -> -x): every vertex must land on the mirror side.
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  const std::vector<int> lm = spread_vertices(m, 8);
  std::vector<std::pair<int, int>> pairs;
  for (int v : lm) pairs.push_back({test::mirror_vertex(m, v), v});
  const LandmarkMap map = landmark_vertex_map(m, m, pairs);
  const auto [wrong_side, off_midplane] =
      test::same_side_counts(m, [&](int v) { return m.V(map.source_vertex[v], 0); });
  ASSERT_GT(off_midplane, 100);
  EXPECT_LT(wrong_side, 0.05 * off_midplane);
}

TEST(LandmarkMap, BothDirectionsEqualTheTwoSingleMaps) {
  const TriangleMesh a = make_humanoid(test::coarse_shape());
  ShapeOptions finer = test::coarse_shape();
  finer.voxel_size = 0.03;
  const TriangleMesh b = make_humanoid(finer);
  std::vector<std::pair<int, int>> pairs, reversed;
  for (int v : spread_vertices(a, 8)) {
    Eigen::Index w = 0;
    (b.V.rowwise() - a.V.row(v)).rowwise().squaredNorm().minCoeff(&w);
    pairs.push_back({v, static_cast<int>(w)});
    reversed.push_back({static_cast<int>(w), v});
  }
  const LandmarkMaps both = landmark_vertex_maps(a, b, pairs);
  EXPECT_EQ(both.to_source.source_vertex, landmark_vertex_map(a, b, pairs).source_vertex);
  EXPECT_EQ(both.to_target.source_vertex, landmark_vertex_map(b, a, reversed).source_vertex);
  EXPECT_EQ(both.to_target.source_vertex.size(), a.V.rows());
}

TEST(LandmarkMap, BadInput) {
  const TriangleMesh m = make_humanoid(test::coarse_shape());
  EXPECT_THROW(landmark_vertex_map(m, m, {{0, 0}, {1, 1}}), InvalidInputError);
  EXPECT_THROW(landmark_vertex_map(m, m, {{0, 0}, {1, 1}, {2, static_cast<int>(m.V.rows())}}), InvalidInputError);
  EXPECT_THROW(landmark_vertex_map(m, m, {{0, 0}, {0, 0}, {0, 0}}), InvalidInputError);  // duplicates dropped
}

}  // namespace
}  // namespace symcorr
