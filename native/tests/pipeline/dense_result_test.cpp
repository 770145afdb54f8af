#include "symcorr/pipeline/dense_result.h"

#include <gtest/gtest.h>

#include "symcorr/core/exceptions.h"
#include "symcorr/pipeline/prepare_shape.h"
#include "symcorr/shapes/procedural.h"

namespace symcorr {
namespace {

TEST(DenseResult, APropWithoutCounterpartGetsNoImage) {
  // A humanoid holding a separate stick, matched against the plain humanoid: the stick is a
  // sub-skeleton of its own with no matched feature, so its vertices map to nothing, and the
  // humanoid's vertices all get a point of the other humanoid.
  const TriangleMesh human = make_humanoid();
  TriangleMesh stick = make_stick(1.0, 0.05);
  for (int i = 0; i < stick.n_vertices(); ++i) {
    const Eigen::RowVector3d p = stick.V.row(i);
    stick.V.row(i) << 1.0 + p[1], -0.3 + p[2], 0.6 + p[0];
  }
  const TriangleMesh composite = merge_meshes({human, stick});
  MatchOptions o;
  const PreparedShape P = prepare_shape(composite, o.prepare);
  const PreparedShape Q = prepare_shape(human, o.prepare);
  const MatchResult r = match_prepared(P, Q, o);
  ASSERT_GE(r.matches.size(), 3u);
  const std::vector<bool> region = matched_region(P, r, true);
  int human_in = 0, stick_in = 0;
  for (int v = 0; v < composite.n_vertices(); ++v) (v < human.n_vertices() ? human_in : stick_in) += region[v];
  EXPECT_EQ(human_in, human.n_vertices());
  EXPECT_EQ(stick_in, 0);

  DenseMapOptions d;
  d.basis_size = 60;
  d.samples = 800;
  const DenseMap map = dense_map_of_match(P, Q, r, d);
  int human_mapped = 0, stick_mapped = 0;
  double err = 0.0;
  for (int v = 0; v < composite.n_vertices(); ++v) {
    const bool mapped = map.to_target.face[v] >= 0;
    if (v >= human.n_vertices()) {
      stick_mapped += mapped;
      continue;
    }
    human_mapped += mapped;
    if (!mapped) continue;
    Eigen::RowVector3d p = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) p += map.to_target.barycentric(v, k) * human.V.row(human.F(map.to_target.face[v], k));
    err += (p - human.V.row(v)).norm();
  }
  EXPECT_EQ(stick_mapped, 0);
  EXPECT_GT(human_mapped, 0.98 * human.n_vertices());
  EXPECT_LT(err / human_mapped, 0.03);  // body height 1.8
  // The other direction: every vertex of the plain humanoid maps onto the composite's humanoid.
  int onto_stick = 0;
  for (int v = 0; v < human.n_vertices(); ++v) onto_stick += map.to_source.vertex[v] >= human.n_vertices();
  EXPECT_EQ(onto_stick, 0);
}

TEST(DenseResult, TooFewMatchesIsAClearError) {
  MatchOptions o;
  const PreparedShape P = prepare_shape(make_humanoid(), o.prepare);
  MatchResult r;
  r.matches.push_back({0, 0, 1.0});
  EXPECT_THROW(dense_map_of_match(P, P, r), InvalidInputError);
}

}  // namespace
}  // namespace symcorr
