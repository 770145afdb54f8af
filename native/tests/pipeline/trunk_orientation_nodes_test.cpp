#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

namespace {

// The quadruped with its tail stretched to about three times its length.
const TriangleMesh &long_tailed_quadruped() {
  static const TriangleMesh m = [] {
    std::vector<Primitive> p = quadruped_primitives();
    p.push_back(
        Primitive::capsule({-1.2, 0, 0.55}, {-2.6, 0, 0.35}, 0.04, 0.035));
    return mesh_from_primitives(p);
  }();
  return m;
}

double max_paired_trunk(const PreparedShape &S) {
  double m = 0;
  for (int f = 0; f < S.n_features(); ++f)
    if (S.partner[f] >= 0 && std::isfinite(S.trunk[f]))
      m = std::max(m, S.trunk[f]);
  return m;
}

} // namespace

TEST(TrunkNormalizationTest, paired_limbs_set_the_scale_not_a_long_tail) {
  PrepareOptions o = MatchOptions::for_mode(MatchMode::Thesis).prepare;
  const PreparedShape S = prepare_shape(long_tailed_quadruped(), o);
  ASSERT_GT(max_paired_trunk(S), 0.0)
      << "no symmetric pair with a trunk distance";
  EXPECT_NEAR(max_paired_trunk(S), 1.0, 1e-9);
  double unpaired_max = 0;
  for (int f = 0; f < S.n_features(); ++f)
    if (S.partner[f] < 0 && std::isfinite(S.trunk[f]))
      unpaired_max = std::max(unpaired_max, S.trunk[f]);
  EXPECT_GT(unpaired_max, 1.0); // the tail reaches beyond the legs

  o.trunk_by_paired = false; // thesis eq. 3.2: the tail is the maximum
  const PreparedShape T = prepare_shape(long_tailed_quadruped(), o);
  for (int f = 0; f < T.n_features(); ++f)
    if (std::isfinite(T.trunk[f]))
      EXPECT_LE(T.trunk[f], 1.0 + 1e-9);
  EXPECT_LT(max_paired_trunk(T), 0.9);
}

TEST(TrunkNormalizationTest, too_few_pairs_fall_back_to_the_largest_of_all) {
  PrepareOptions o = MatchOptions::for_mode(MatchMode::Thesis).prepare;
  const PreparedShape S = prepare_shape(long_tailed_quadruped(), o);
  ASSERT_GT(max_paired_trunk(S), 0.0);
  // More pairs required than the quadruped has: every core path falls back to the thesis's
  // normalization, exactly as with trunk_by_paired off.
  o.trunk_min_pairs = 10;
  const PreparedShape few = prepare_shape(long_tailed_quadruped(), o);
  o.trunk_min_pairs = 2;
  o.trunk_by_paired = false;
  const PreparedShape thesis = prepare_shape(long_tailed_quadruped(), o);
  ASSERT_EQ(few.trunk.size(), thesis.trunk.size());
  for (size_t f = 0; f < few.trunk.size(); ++f) {
    if (std::isfinite(thesis.trunk[f])) EXPECT_DOUBLE_EQ(few.trunk[f], thesis.trunk[f]);
    else EXPECT_FALSE(std::isfinite(few.trunk[f]));
  }
  EXPECT_LT(max_paired_trunk(few), 0.9);  // the tail sets the scale again
}

TEST(TrunkNormalizationTest, orientation_nodes_are_the_ends) {
  const PreparedShape S = prepare_shape(
      make_humanoid(), MatchOptions::for_mode(MatchMode::Thesis).prepare);
  ASSERT_EQ(static_cast<int>(S.orientation_node.size()), S.n_features());
  for (int f = 0; f < S.n_features(); ++f) {
    const int v = S.features[f].node;
    const bool core =
        std::find(S.structure.core_nodes.begin(), S.structure.core_nodes.end(),
                  v) != S.structure.core_nodes.end();
    EXPECT_EQ(S.orientation_node[f], S.features[f].kind == NodeKind::End);
    if (core)
      EXPECT_FALSE(S.orientation_node[f]);
  }
}

namespace {

// For each feature of P, the feature of Q whose surface vertex is the same
// input vertex, or -1.
std::vector<int> same_vertex_features(const PreparedShape &P,
                                      const PreparedShape &Q) {
  std::vector<int> out(P.n_features(), -1);
  for (int f = 0; f < P.n_features(); ++f)
    for (int g = 0; g < Q.n_features(); ++g)
      if ((P.mesh.V.row(P.features[f].surface_vertex) -
           Q.mesh.V.row(Q.features[g].surface_vertex))
              .norm() < 0.05)
        out[f] = g;
  return out;
}

// Sign pattern of the orientation triples of S over the features in `ids`
// (mapped by `map`).
struct Signs {
  int compared = 0, nonzero = 0, same = 0, opposite = 0;
};

Signs compare_handedness(const PreparedShape &P, const PreparedShape &Q,
                         const std::vector<int> &map) {
  Signs s;
  const int F = P.n_features();
  for (int a = 0; a < F; ++a)
    for (int b = a + 1; b < F; ++b)
      for (int c = b + 1; c < F; ++c) {
        if (!P.orientation_node[a] || !P.orientation_node[b] ||
            !P.orientation_node[c])
          continue;
        if (map[a] < 0 || map[b] < 0 || map[c] < 0)
          continue;
        if (!Q.orientation_node[map[a]] || !Q.orientation_node[map[b]] ||
            !Q.orientation_node[map[c]])
          continue;
        ++s.compared;
        const double hp = P.hand(a, b, c), hq = Q.hand(map[a], map[b], map[c]);
        if (std::abs(hp) < 0.25 || std::abs(hq) < 0.25)
          continue; // the test's confidence threshold
        ++s.nonzero;
        (hp > 0) == (hq > 0) ? ++s.same : ++s.opposite;
      }
  return s;
}

} // namespace

TEST(OrientationHandednessTest,
     mirror_image_flips_every_confident_triple_and_a_move_keeps_them) {
  // Handedness in the oriented canonical form.
  {
    const PrepareOptions o = MatchOptions::for_mode(MatchMode::Thesis).prepare;
    const TriangleMesh m = make_quadruped();
    const PreparedShape P = prepare_shape(m, o);
    TriangleMesh mirror =
        m; // x -> -x with the winding reversed: still outward-facing
    mirror.V.col(0) = -mirror.V.col(0);
    mirror.F.col(1).swap(mirror.F.col(2));
    TriangleMesh moved = m;
    moved.V.rowwise() += Eigen::RowVector3d(0.3, -0.2, 0.1);
    const PreparedShape Qm = prepare_shape(mirror, o),
                        Qt = prepare_shape(moved, o);
    // Features of the mirror image sit at the mirrored positions: map them
    // through the vertex ids.
    TriangleMesh unmirrored = Qm.mesh;
    unmirrored.V.col(0) = -unmirrored.V.col(0);
    PreparedShape Qm_as_p = Qm;
    Qm_as_p.mesh = unmirrored;
    PreparedShape Qt_as_p = Qt;
    Qt_as_p.mesh.V.rowwise() -= Eigen::RowVector3d(0.3, -0.2, 0.1);
    const Signs mirrored =
        compare_handedness(P, Qm, same_vertex_features(P, Qm_as_p));
    const Signs translated =
        compare_handedness(P, Qt, same_vertex_features(P, Qt_as_p));
    // The quadruped's legs, head and tail give confident triples (not all
    // ambiguous).
    EXPECT_GE(mirrored.nonzero, 4) << "compared " << mirrored.compared;
    EXPECT_EQ(mirrored.same, 0);
    EXPECT_GE(translated.nonzero, 4) << "compared " << translated.compared;
    EXPECT_EQ(translated.opposite, 0);
  }
}

