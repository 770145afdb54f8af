// Area helpers of core/mesh.h: vertex areas share out the surface area, a third per corner.
#include "symcorr/core/mesh.h"

#include <gtest/gtest.h>

#include "symcorr/shapes/primitives.h"

using namespace symcorr;

TEST(MeshTest, vertex_areas_share_out_the_surface_area) {
  TriangleMesh m = make_icosphere(2);
  const Eigen::VectorXd a = vertex_areas(m);
  ASSERT_EQ(a.size(), m.n_vertices());
  EXPECT_NEAR(a.sum(), surface_area(m), 1e-12);
  EXPECT_GT(a.minCoeff(), 0.0);
  // One face alone: a third of its area at each corner; an unreferenced vertex gets 0.
  TriangleMesh t;
  t.V.resize(4, 3);
  t.V << 0, 0, 0, 2, 0, 0, 0, 3, 0, 5, 5, 5;
  t.F.resize(1, 3);
  t.F << 0, 1, 2;
  const Eigen::VectorXd b = vertex_areas(t);
  for (int v = 0; v < 3; ++v) EXPECT_NEAR(b[v], 1.0, 1e-15);
  EXPECT_EQ(b[3], 0.0);
}
