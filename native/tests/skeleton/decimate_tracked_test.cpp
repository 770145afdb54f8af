// decimate_tracked (lazy quadric decimater) against the OpenMesh DecimaterT reference.
#include "symcorr/skeleton/decimate_tracked.h"

#include <gtest/gtest.h>

#include "helpers.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

namespace {

void expect_identical(const DecimatedMesh& a, const DecimatedMesh& b, const std::string& what) {
  ASSERT_EQ(a.mesh.n_vertices(), b.mesh.n_vertices()) << what;
  ASSERT_EQ(a.mesh.n_faces(), b.mesh.n_faces()) << what;
  EXPECT_TRUE(a.mesh.V == b.mesh.V) << what << ": vertex positions differ";
  EXPECT_TRUE(a.mesh.F == b.mesh.F) << what << ": faces differ";
  EXPECT_EQ(a.vertex_map, b.vertex_map) << what;
}

void expect_complete_map(const DecimatedMesh& d, int n_input) {
  ASSERT_EQ(static_cast<int>(d.vertex_map.size()), n_input);
  std::vector<bool> hit(d.mesh.n_vertices(), false);
  for (int v : d.vertex_map) {
    ASSERT_GE(v, 0);
    ASSERT_LT(v, d.mesh.n_vertices());
    hit[v] = true;
  }
  // Every surviving vertex is the image of (at least) itself.
  for (int o = 0; o < d.mesh.n_vertices(); ++o) EXPECT_TRUE(hit[o]) << "output vertex " << o;
}

}  // namespace

TEST(DecimateTrackedTest, matches_the_openmesh_decimater) {
  const std::vector<std::pair<std::string, TriangleMesh>> meshes = {
      {"quadruped", make_quadruped()}, {"humanoid", make_humanoid()}, {"octopus", make_octopus(6)}};
  for (const auto& [name, m] : meshes)
    for (int target : {3000, 400})
      for (double aspect : {5.0, 0.0}) {
        const std::string what = name + " target " + std::to_string(target) + " aspect " + std::to_string(aspect);
        ASSERT_GT(m.n_vertices(), target) << what;
        const DecimatedMesh fast = decimate_tracked(m, target, aspect);
        const DecimatedMesh ref = decimate_tracked_reference(m, target, aspect);
        EXPECT_LE(fast.mesh.n_vertices(), target) << what;
        expect_identical(fast, ref, what);
        expect_complete_map(fast, m.n_vertices());
      }
}

TEST(DecimateTrackedTest, matches_the_openmesh_decimater_on_real_meshes) {
  if (!test::has_data()) GTEST_SKIP() << "benchmark data not found at " << test::data_dir();
  // cat0 is open (boundary rules of the collapse test), 2 and wolf0 are closed.
  for (const char* path : {"tosca/wolf0.off", "shrec07/2.off", "tosca/cat0.off"}) {
    const TriangleMesh m = read_mesh(test::data_dir() + "/" + path);
    const DecimatedMesh fast = decimate_tracked(m, 3000);
    const DecimatedMesh ref = decimate_tracked_reference(m, 3000);
    expect_identical(fast, ref, path);
    expect_complete_map(fast, m.n_vertices());
  }
}

TEST(DecimateTrackedTest, reports_monotonic_progress) {
  const TriangleMesh m = make_quadruped();
  std::vector<double> seen;
  decimate_tracked(m, 1000, 5.0, [&](double f) { seen.push_back(f); });
  ASSERT_GE(seen.size(), 5u);
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_GE(seen[i], 0.0);
    EXPECT_LE(seen[i], 1.0);
    if (i > 0) EXPECT_GE(seen[i], seen[i - 1]);
  }
  EXPECT_GT(seen.back(), 0.9);
}

TEST(DecimateTrackedTest, small_mesh_is_returned_unchanged) {
  const TriangleMesh m = make_stick(1.0, 0.1);
  const DecimatedMesh d = decimate_tracked(m, m.n_vertices());
  EXPECT_TRUE(d.mesh.V == m.V);
  EXPECT_TRUE(d.mesh.F == m.F);
  for (int v = 0; v < m.n_vertices(); ++v) EXPECT_EQ(d.vertex_map[v], v);
}
