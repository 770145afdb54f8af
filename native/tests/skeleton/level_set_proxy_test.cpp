// Tests of the level-set remesher (symcorr/skeleton/level_set_proxy.h).
#include <gtest/gtest.h>

#include "topology_helpers.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/topology.h"
#include "symcorr/shapes/primitives.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/level_set_proxy.h"

using namespace symcorr;

namespace {

constexpr double kPi = 3.14159265358979323846;

using symcorr::test::Topo;
using symcorr::test::topo;

void expect_closed_manifold(const LevelSetProxy& r, int n_components, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_GT(r.mesh.n_faces(), 0);
  const Topo t = topo(r.mesh);
  EXPECT_EQ(t.n_boundary, 0) << "not closed";
  EXPECT_EQ(t.n_nonmanifold, 0) << "not edge-manifold";
  EXPECT_EQ(t.n_components, n_components);
  EXPECT_EQ(r.n_components, n_components);
  EXPECT_GT(mesh_signed_volume(r.mesh), 0.0) << "not outward oriented";
  EXPECT_EQ(static_cast<int>(r.mesh.face_polygon.size()), r.mesh.n_faces());
  EXPECT_GT(r.voxel_size, 0.0);
}

TriangleMesh translated(TriangleMesh m, const Eigen::Vector3d& t) {
  m.V.rowwise() += t.transpose();
  return m;
}

/// Volume of a ball of radius `r`.
double ball(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

}  // namespace

TEST(LevelSetProxyTest, closed_sphere_becomes_a_solid_not_a_shell) {
  const TriangleMesh s = make_icosphere(5);
  const LevelSetProxy r = level_set_remesh(s);
  expect_closed_manifold(r, 1, "sphere");
  EXPECT_EQ(topo(r.mesh).euler, 2);
  EXPECT_NEAR(r.voxel_size, 2.0 * std::sqrt(3.0) / 150.0, 1e-3);
  // The proxy is the input dilated by iso_offset_voxels voxels.
  const double R = 1.0 + LevelSetOptions{}.iso_offset_voxels * r.voxel_size;
  EXPECT_NEAR(mesh_signed_volume(r.mesh), ball(R), 0.01 * ball(R));
  double worst = 0.0;
  for (int v = 0; v < r.mesh.n_vertices(); ++v)
    worst = std::max(worst, std::abs(r.mesh.V.row(v).norm() - R));
  EXPECT_LT(worst, 0.2 * r.voxel_size);
}

TEST(LevelSetProxyTest, sphere_with_holes_is_closed_manifold) {
  const TriangleMesh s = make_icosphere(5);
  std::vector<int> holes;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0),
                                   Eigen::Vector3d(0, -1, 0)})
    for (int f : faces_within(s, c, 0.25)) holes.push_back(f);
  const TriangleMesh open = remove_faces(s, holes);
  ASSERT_GT(topo(open).n_boundary, 0);
  const LevelSetProxy r = level_set_remesh(open);
  expect_closed_manifold(r, 1, "sphere with three holes");
}

TEST(LevelSetProxyTest, small_holes_are_sealed) {
  // Holes narrower than ~2 × offset: the interior stays filled.
  const TriangleMesh s = make_icosphere(5);  // edges ~0.038, voxel ~0.023
  std::vector<int> holes;
  for (int f = 0; f < s.n_faces(); f += 97) holes.push_back(f);  // ~210 single-face holes
  const TriangleMesh open = remove_faces(s, holes);
  ASSERT_GT(topo(open).n_boundary, 500);
  const LevelSetProxy r = level_set_remesh(open);
  expect_closed_manifold(r, 1, "sphere with pin holes");
  EXPECT_GT(mesh_signed_volume(r.mesh), 0.97 * ball(1.0));
  EXPECT_EQ(topo(r.mesh).euler, 2);
}

TEST(LevelSetProxyTest, large_hole_gives_a_closed_thin_shell) {
  // Documents the limitation: a hole wider than the offset lets the exterior
  // in, so the open sphere becomes a closed shell of thickness ~2 × offset.
  const TriangleMesh s = make_icosphere(5);
  const TriangleMesh open = remove_faces(s, faces_within(s, Eigen::Vector3d(0, 0, 1), 0.5));
  const LevelSetProxy r = level_set_remesh(open);
  expect_closed_manifold(r, 1, "sphere with a cap removed");
  EXPECT_EQ(topo(r.mesh).euler, 2);
  const double shell = 4.0 * kPi * 2.0 * LevelSetOptions{}.iso_offset_voxels * r.voxel_size;
  EXPECT_LT(mesh_signed_volume(r.mesh), 2.0 * shell);
  EXPECT_GT(mesh_signed_volume(r.mesh), 0.4 * shell);
}

TEST(LevelSetProxyTest, overlapping_spheres_fuse_into_one_component) {
  const TriangleMesh a = make_icosphere(4), b = translated(make_icosphere(4), {1.2, 0, 0});
  const LevelSetProxy r = level_set_remesh(merge_meshes({a, b}));
  expect_closed_manifold(r, 1, "two overlapping spheres");
  EXPECT_EQ(topo(r.mesh).euler, 2);
  // Union of two balls of radius R (dilated by the offset) 1.2 apart: 2·ball − lens.
  const double R = 1.0 + LevelSetOptions{}.iso_offset_voxels * r.voxel_size, d = 1.2;
  const double lens = kPi * (4.0 * R + d) * (2.0 * R - d) * (2.0 * R - d) / 12.0;
  const double expected = 2.0 * ball(R) - lens;
  EXPECT_NEAR(mesh_signed_volume(r.mesh), expected, 0.01 * expected);
}

TEST(LevelSetProxyTest, disjoint_spheres_stay_two_components) {
  const TriangleMesh a = make_icosphere(4), b = translated(make_icosphere(4), {3.0, 0, 0});
  const LevelSetProxy r = level_set_remesh(merge_meshes({a, b}));
  expect_closed_manifold(r, 2, "two disjoint spheres");
  EXPECT_EQ(topo(r.mesh).euler, 4);
  EXPECT_EQ(r.n_dropped_components, 0);
}

TEST(LevelSetProxyTest, enclosed_components_are_absorbed) {
  // An inner sphere (e.g. an eyeball inside a head) lies in the filled solid.
  const TriangleMesh outer = make_icosphere(4);
  const LevelSetProxy ref = level_set_remesh(outer);
  const LevelSetProxy r = level_set_remesh(merge_meshes({outer, make_icosphere(3, 0.5)}));
  expect_closed_manifold(r, 1, "sphere in a sphere");
  EXPECT_TRUE(r.mesh.F == ref.mesh.F);
  EXPECT_NEAR(mesh_signed_volume(r.mesh), mesh_signed_volume(ref.mesh), 1e-9);
}

TEST(LevelSetProxyTest, figure_and_prop_survive_and_specks_are_dropped) {
  const TriangleMesh figure = make_humanoid();
  const TriangleMesh prop = translated(make_stick(), {1.4, 0, 0.8});      // beside the figure
  const TriangleMesh speck = translated(make_icosphere(2, 0.01), {-1.2, 0, 0.2});
  const TriangleMesh all = merge_meshes({figure, prop, speck});
  const LevelSetProxy r = level_set_remesh(all);
  expect_closed_manifold(r, 2, "figure + prop (+ dropped speck)");
  EXPECT_EQ(r.n_dropped_components, 1);
  // The stick's component is still there, on the right of the figure.
  EXPECT_GT(r.mesh.V.col(0).maxCoeff(), 2.1);
  LevelSetOptions keep_all;
  keep_all.min_component_area_ratio = 0.0;
  const LevelSetProxy r2 = level_set_remesh(all, keep_all);
  expect_closed_manifold(r2, 3, "keep every component");
}

TEST(LevelSetProxyTest, non_manifold_self_intersecting_input_is_repaired) {
  // A sphere, a second sphere through it, a fin of three triangles sharing an
  // edge (non-manifold) and an open square sheet cutting through everything.
  TriangleMesh fin;
  fin.V.resize(5, 3);
  fin.V << 0, 0, 0.9, 0, 0, 1.6, 0.5, 0, 1.2, -0.4, 0.3, 1.2, -0.4, -0.3, 1.2;
  fin.F.resize(3, 3);
  fin.F << 0, 1, 2, 0, 1, 3, 0, 1, 4;
  TriangleMesh sheet;
  sheet.V.resize(4, 3);
  sheet.V << -1.5, -1.5, 0.1, 1.5, -1.5, 0.1, 1.5, 1.5, 0.1, -1.5, 1.5, 0.1;
  sheet.F.resize(2, 3);
  sheet.F << 0, 1, 2, 0, 2, 3;
  const TriangleMesh input = merge_meshes(
      {make_icosphere(4), translated(make_icosphere(3, 0.6), {0.7, 0.2, 0}), fin, sheet});
  ASSERT_GT(topo(input).n_nonmanifold, 0);
  const LevelSetProxy r = level_set_remesh(input);
  expect_closed_manifold(r, 1, "broken soup");
}

TEST(LevelSetProxyTest, face_orientation_does_not_matter) {
  TriangleMesh s = make_icosphere(4);
  const LevelSetProxy ref = level_set_remesh(s);
  for (int f = 0; f < s.n_faces(); f += 2) std::swap(s.F(f, 1), s.F(f, 2));
  const LevelSetProxy r = level_set_remesh(s);
  expect_closed_manifold(r, 1, "half the faces flipped");
  ASSERT_EQ(r.mesh.n_vertices(), ref.mesh.n_vertices());
  EXPECT_TRUE(r.mesh.F == ref.mesh.F);
  EXPECT_LT((r.mesh.V - ref.mesh.V).cwiseAbs().maxCoeff(), 1e-6 * r.voxel_size);
}

TEST(LevelSetProxyTest, degenerate_faces_are_skipped) {
  const TriangleMesh s = make_icosphere(4);
  TriangleMesh d = s;
  d.F.conservativeResize(s.n_faces() + 3, 3);
  d.F.row(s.n_faces()) << 0, 0, 1;      // repeated index
  d.F.row(s.n_faces() + 1) << 2, 2, 2;  // a point
  d.V.conservativeResize(s.n_vertices() + 1, 3);
  d.V.row(s.n_vertices()) = d.V.row(5);  // coincident copy of vertex 5: zero area
  d.F.row(s.n_faces() + 2) << 5, s.n_vertices(), 6;
  d.face_polygon.resize(d.n_faces(), 0);
  const LevelSetProxy r = level_set_remesh(d), ref = level_set_remesh(s);
  EXPECT_EQ(r.n_skipped_faces, 3);
  EXPECT_TRUE(r.mesh.F == ref.mesh.F);
  EXPECT_TRUE(r.mesh.V == ref.mesh.V);
}

TEST(LevelSetProxyTest, throws_on_garbage) {
  TriangleMesh coincident;
  coincident.V = RowMatrixX3d::Constant(10, 3, 0.5);
  coincident.F.resize(3, 3);
  coincident.F << 0, 1, 2, 3, 4, 5, 6, 7, 8;
  EXPECT_THROW(level_set_remesh(coincident), InvalidInputError);

  TriangleMesh collinear;
  collinear.V.resize(4, 3);
  collinear.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0;
  collinear.F.resize(2, 3);
  collinear.F << 0, 1, 2, 1, 2, 3;
  EXPECT_THROW(level_set_remesh(collinear), InvalidInputError);

  EXPECT_THROW(level_set_remesh(TriangleMesh{}), InvalidInputError);

  TriangleMesh bad_index = make_icosphere(1);
  bad_index.F(3, 1) = bad_index.n_vertices();
  EXPECT_THROW(level_set_remesh(bad_index), InvalidInputError);

  TriangleMesh nan = make_icosphere(1);
  nan.V(4, 2) = std::nan("");
  EXPECT_THROW(level_set_remesh(nan), InvalidInputError);

  LevelSetOptions o;
  o.voxel_size_ratio = 0.0;
  EXPECT_THROW(level_set_remesh(make_icosphere(1), o), InvalidInputError);
  o = LevelSetOptions{};
  o.iso_offset_voxels = 0.25;  // could leak through a closed surface
  EXPECT_THROW(level_set_remesh(make_icosphere(1), o), InvalidInputError);
  o = LevelSetOptions{};
  o.max_voxels = 1000;
  EXPECT_THROW(level_set_remesh(make_icosphere(1), o), InvalidInputError);
}

TEST(LevelSetProxyTest, throws_topology_error_when_nothing_is_extracted) {
  // Two tiny triangles placed exactly between voxel centres (sqrt(3)/2 voxel
  // from every centre, more than the 0.75-voxel offset): no voxel is solid.
  LevelSetOptions o;
  o.voxel_size_ratio = 1.0 / (87.0 * std::sqrt(3.0));  // box corner at index (43.5, 43.5, 43.5)
  const double a = 1.0, e = 1e-3;  // area well above the degenerate-face tolerance
  TriangleMesh m;
  m.V.resize(6, 3);
  m.V << -a, -a, -a, -a + e, -a, -a, -a, -a + e, -a, a, a, a, a - e, a, a, a, a - e, a;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 3, 4, 5;
  EXPECT_THROW(level_set_remesh(m, o), TopologyError);
}

TEST(LevelSetProxyTest, mesh_far_from_origin_keeps_precision) {
  const Eigen::Vector3d t(1e5, -2e5, 3e5);
  const LevelSetProxy r = level_set_remesh(translated(make_icosphere(4), t));
  expect_closed_manifold(r, 1, "translated sphere");
  const double R = 1.0 + LevelSetOptions{}.iso_offset_voxels * r.voxel_size;
  double worst = 0.0;
  for (int v = 0; v < r.mesh.n_vertices(); ++v)
    worst = std::max(worst, std::abs((r.mesh.V.row(v).transpose() - t).norm() - R));
  EXPECT_LT(worst, 0.2 * r.voxel_size);
}

TEST(LevelSetProxyTest, remeshed_shapes_keep_their_genus) {
  const LevelSetProxy t = level_set_remesh(make_torus());
  expect_closed_manifold(t, 1, "torus");
  EXPECT_EQ(topo(t.mesh).euler, 0);
  const LevelSetProxy d = level_set_remesh(make_double_torus());
  expect_closed_manifold(d, 1, "double torus");
  EXPECT_EQ(topo(d.mesh).euler, -2);
  const LevelSetProxy h = level_set_remesh(make_humanoid());
  expect_closed_manifold(h, 1, "humanoid");
  EXPECT_EQ(topo(h.mesh).euler, 2);
}

TEST(LevelSetProxyTest, result_is_deterministic_and_thread_count_independent) {
  const TriangleMesh q = make_quadruped();
  LevelSetOptions serial;
  serial.n_threads = 1;
  const LevelSetProxy a = level_set_remesh(q), b = level_set_remesh(q), c = level_set_remesh(q, serial);
  EXPECT_TRUE(a.mesh.V == b.mesh.V);
  EXPECT_TRUE(a.mesh.F == b.mesh.F);
  EXPECT_TRUE(a.mesh.V == c.mesh.V);
  EXPECT_TRUE(a.mesh.F == c.mesh.F);
}

TEST(LevelSetProxyTest, random_soups_and_blobs_give_closed_manifold_meshes) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  // Random triangle soups (self-intersecting, open, non-manifold) at various resolutions.
  for (int trial = 0; trial < 12; ++trial) {
    const int nt = 20 + 40 * trial;
    TriangleMesh m;
    m.V.resize(3 * nt, 3);
    m.F.resize(nt, 3);
    for (int t = 0; t < nt; ++t) {
      const Eigen::Vector3d c(U(rng), U(rng), U(rng));
      for (int k = 0; k < 3; ++k) {
        m.V.row(3 * t + k) = (c + 0.3 * Eigen::Vector3d(U(rng), U(rng), U(rng))).transpose();
        m.F(t, k) = 3 * t + k;
      }
    }
    LevelSetOptions o;
    o.voxel_size_ratio = 1.0 / (30 + 10 * trial);
    o.min_component_area_ratio = 0.0;
    const LevelSetProxy r = level_set_remesh(m, o);
    const Topo tp = topo(r.mesh);
    EXPECT_EQ(tp.n_boundary, 0) << "soup " << trial;
    EXPECT_EQ(tp.n_nonmanifold, 0) << "soup " << trial;
    EXPECT_EQ(tp.n_components, r.n_components) << "soup " << trial;
  }
  // Random blobby shapes contoured at coarse voxel sizes (voxel-scale pinches).
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Primitive> prims;
    for (int i = 0; i < 3 + trial % 7; ++i) {
      const Eigen::Vector3d a(U(rng), U(rng), U(rng)), b(U(rng), U(rng), U(rng));
      prims.push_back(Primitive::capsule(a, b, 0.03 + 0.07 * (U(rng) + 1), 0.03 + 0.05 * (U(rng) + 1)));
    }
    ShapeOptions o;
    o.voxel_size = 0.04 + 0.02 * U(rng);
    o.blend_radius = trial % 2 ? 0.0 : 0.05;
    const TriangleMesh m = mesh_from_primitives(prims, o);
    const Topo tp = topo(m);
    EXPECT_EQ(tp.n_boundary, 0) << "blob " << trial;
    EXPECT_EQ(tp.n_nonmanifold, 0) << "blob " << trial;
  }
}

TEST(LevelSetProxyTest, contour_sampled_field_extracts_a_sphere) {
  SampledField f;
  f.voxel_size = 0.05;
  f.first_index = Eigen::Vector3i::Constant(-20);
  f.size = Eigen::Vector3i::Constant(41);
  f.values.resize(41 * 41 * 41);
  for (int k = 0; k < 41; ++k)
    for (int j = 0; j < 41; ++j)
      for (int i = 0; i < 41; ++i)
        f.values[f.index(i, j, k)] = static_cast<float>(
            (Eigen::Vector3d(i - 20, j - 20, k - 20) * f.voxel_size).norm() - 0.6);
  const TriangleMesh m = contour_sampled_field(f);
  const Topo t = topo(m);
  EXPECT_EQ(t.n_boundary, 0);
  EXPECT_EQ(t.n_nonmanifold, 0);
  EXPECT_EQ(t.n_components, 1);
  EXPECT_EQ(t.euler, 2);
  EXPECT_NEAR(mesh_signed_volume(m), ball(0.6), 0.02 * ball(0.6));
  // The isovalue shifts the surface.
  EXPECT_NEAR(mesh_signed_volume(contour_sampled_field(f, 0.1)), ball(0.7), 0.02 * ball(0.7));
  // No crossing: empty mesh.
  std::fill(f.values.begin(), f.values.end(), 1.0f);
  EXPECT_EQ(contour_sampled_field(f).n_faces(), 0);
  f.values.pop_back();
  EXPECT_THROW(contour_sampled_field(f), InvalidInputError);
}

TEST(LevelSetProxyTest, remesh_of_56k_faces_single_thread_is_closed_manifold) {
  // Timing of this case lives in the benchmark (symcorr_bench), not here.
  ShapeOptions fine;
  fine.voxel_size = 0.0098;
  const TriangleMesh input = make_humanoid(fine);
  ASSERT_GT(input.n_faces(), 50000);
  LevelSetOptions o;
  o.n_threads = 1;
  const LevelSetProxy r = level_set_remesh(input, o);
  expect_closed_manifold(r, 1, "fine humanoid");
}
