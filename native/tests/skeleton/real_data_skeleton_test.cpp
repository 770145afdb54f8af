// Real-data checks on ../shared/data (skipped when the data is absent):
// every extremity landmark has a skeleton end node whose surface vertices (its
// own, or its tip vertex) come within 0.1·sqrt(area) of it, measured
// geodesically (heat method).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <limits>

#include "helpers.h"
#include "symcorr/features/feature_nodes.h"
#include "symcorr/geodesics/heat_method.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/skeleton/extract_skeleton.h"

using namespace symcorr;

namespace {

struct Case {
  std::string mesh;        // relative to the data dir
  std::string landmarks;   // relative to the data dir
  std::vector<int> tips;   // rows of the landmark file that are extremities
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.mesh; }

const std::vector<int> kHumanTips = {0, 1, 11, 12, 33};   // toes, middle fingers, top of head (c1.info)
const std::vector<int> kFourlegTips = {0, 5, 7, 9, 11};   // mouth tip, four leg tips (c20.info / cat.info)

class ExtremityCoverage : public ::testing::TestWithParam<Case> {};

TEST_P(ExtremityCoverage, every_tip_landmark_has_a_nearby_end_node) {
  if (!test::has_data()) GTEST_SKIP() << "benchmark data not found at " << test::data_dir();
  const Case& c = GetParam();
  const TriangleMesh mesh = read_mesh(test::data_dir() + "/" + c.mesh);
  const std::vector<int> lm = test::read_landmark_ids(test::data_dir() + "/" + c.landmarks);
  const SkeletonResult res = extract_skeleton(mesh);
  const Skeleton& s = res.skeleton;
  const HeatMethodSolver heat(mesh);
  const double tol = 0.1 * std::sqrt(surface_area(mesh));
  for (int row : c.tips) {
    ASSERT_LT(row, static_cast<int>(lm.size()));
    const Eigen::VectorXd d = heat.distance(lm[row]);
    double best = std::numeric_limits<double>::infinity();
    // An end node's surface: its own vertices and its tip vertex (feature_surface_vertex).
    for (int v = 0; v < mesh.n_vertices(); ++v)
      if (s.kind[s.vertex_node[v]] == NodeKind::End) best = std::min(best, d[v]);
    for (int i = 0; i < s.n_nodes(); ++i)
      if (s.kind[i] == NodeKind::End) best = std::min(best, d[feature_surface_vertex(s, mesh, i)]);
    EXPECT_LE(best, tol) << c.mesh << ": landmark row " << row << " (vertex " << lm[row]
                         << ") is " << best / std::sqrt(surface_area(mesh)) << "·sqrt(area) from every end node";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shrec07AndTosca, ExtremityCoverage,
    ::testing::Values(Case{"shrec07/1.off", "shrec07/corrs/1.vts", kHumanTips},
                      Case{"shrec07/2.off", "shrec07/corrs/2.vts", kHumanTips},
                      Case{"shrec07/3.off", "shrec07/corrs/3.vts", kHumanTips},
                      Case{"shrec07/4.off", "shrec07/corrs/4.vts", kHumanTips},
                      Case{"shrec07/381.off", "shrec07/corrs/381.vts", kFourlegTips},
                      Case{"shrec07/382.off", "shrec07/corrs/382.vts", kFourlegTips},
                      Case{"shrec07/383.off", "shrec07/corrs/383.vts", kFourlegTips},
                      Case{"shrec07/384.off", "shrec07/corrs/384.vts", kFourlegTips},
                      Case{"tosca/cat0.off", "tosca/corrs/cat.pid", kFourlegTips}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string n = info.param.mesh;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(RealDataSkeletonTest, open_cat_mesh_is_repaired_and_fully_mapped) {
  if (!test::has_data()) GTEST_SKIP() << "benchmark data not found";
  const TriangleMesh mesh = read_mesh(test::data_dir() + "/tosca/cat0.off");
  const SkeletonResult res = extract_skeleton(mesh);
  ASSERT_EQ(res.components.size(), 1u);
  EXPECT_EQ(res.components[0].proxy, "holes-filled");
  EXPECT_FALSE(res.mesh_report.is_closed());
  EXPECT_EQ(static_cast<int>(res.skeleton.vertex_node.size()), mesh.n_vertices());
  EXPECT_NO_THROW(validate_skeleton(res.skeleton, mesh.n_vertices()));
}

}  // namespace
