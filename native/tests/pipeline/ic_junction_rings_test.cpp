// The IC table's junction columns start from the junction's ring of mapped surface vertices
// (PrepareOptions::ic_junction_rings) instead of its single closest vertex.
#include <gtest/gtest.h>

#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

TEST(ICJunctionRingsTest, junction_columns_measure_from_the_ring_and_ends_are_unchanged) {
  PrepareOptions on = MatchOptions::for_mode(MatchMode::Thesis).prepare;
  const PreparedShape ring = prepare_shape(make_humanoid(), on);
  PrepareOptions off = on;
  off.ic_junction_rings = false;
  const PreparedShape point = prepare_shape(ring.mesh, off, &ring.skeleton);
  ASSERT_EQ(ring.n_features(), point.n_features());
  const int F = ring.n_features();
  int junction_pairs = 0, shorter = 0;
  for (int i = 0; i < F; ++i)
    for (int j = 0; j < F; ++j) {
      if (i == j) continue;
      const bool end_i = ring.features[i].kind == NodeKind::End, end_j = ring.features[j].kind == NodeKind::End;
      const double a = ring.ic->point_distance(i, j), b = point.ic->point_distance(i, j);
      if (end_i && end_j) {
        EXPECT_NEAR(a, b, 1e-12) << i << " " << j;  // tips are still points
      } else {
        ++junction_pairs;
        // A ring (the body's cross-section) is nearer to everything than one of its vertices, up to
        // the heat method's asymmetry; on this humanoid 2 of the 23 junction pairs get more than
        // 5% nearer (its junction rings are narrow bands next to the closest vertex).
        EXPECT_LE(a, b * 1.05 + 1e-9) << i << " " << j;
        shorter += a < 0.95 * b;
      }
    }
  ASSERT_GT(junction_pairs, 0);
  EXPECT_GE(shorter, 1);
}
