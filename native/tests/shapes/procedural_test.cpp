// Tests of the procedural test shapes (symcorr/shapes/procedural.h).
#include <gtest/gtest.h>

#include "topology_helpers.h"

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/topology.h"
#include "symcorr/shapes/primitives.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;

namespace {

constexpr double kPi = 3.14159265358979323846;

using symcorr::test::Topo;
using symcorr::test::topo;

/// Closed, edge-manifold, single component, outward, given Euler characteristic.
void expect_closed_shape(const TriangleMesh& m, int euler, const std::string& name) {
  SCOPED_TRACE(name);
  ASSERT_GT(m.n_faces(), 0);
  const Topo t = topo(m);
  EXPECT_EQ(t.n_boundary, 0) << "not closed";
  EXPECT_EQ(t.n_nonmanifold, 0) << "not edge-manifold";
  EXPECT_EQ(t.n_components, 1);
  EXPECT_EQ(t.euler, euler);
  EXPECT_GT(mesh_signed_volume(m), 0.0) << "not outward oriented";
  EXPECT_EQ(static_cast<int>(m.face_polygon.size()), m.n_faces());
  for (int f = 0; f < m.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(m.F(f, k) >= 0 && m.F(f, k) < m.n_vertices());
}

/// Nearest-vertex queries through a uniform hash grid.
class VertexGrid {
 public:
  VertexGrid(const TriangleMesh& m, double cell) : m_(m), cell_(cell) {
    for (int v = 0; v < m.n_vertices(); ++v) cells_[key(cell_of(m.V.row(v).transpose()))].push_back(v);
  }
  /// Distance to the nearest vertex, or +inf beyond one cell.
  double nearest(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i c = cell_of(p);
    double best = std::numeric_limits<double>::infinity();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (int v : it->second) best = std::min(best, (m_.V.row(v).transpose() - p).norm());
        }
    return best;
  }

 private:
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static long long key(const Eigen::Vector3i& c) {
    return ((static_cast<long long>(c.x()) + 100000) * 200003LL + (c.y() + 100000)) * 200003LL +
           (c.z() + 100000);
  }
  const TriangleMesh& m_;
  double cell_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

/// Largest distance from a transformed vertex to the nearest vertex of the mesh.
double max_transform_mismatch(const TriangleMesh& m,
                              const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& T,
                              double cell) {
  VertexGrid grid(m, cell);
  double worst = 0.0;
  for (int v = 0; v < m.n_vertices(); ++v)
    worst = std::max(worst, grid.nearest(T(m.V.row(v).transpose())));
  return worst;
}

struct NamedShape {
  std::string name;
  std::function<TriangleMesh(const ShapeOptions&)> make;
  int euler;
};

std::vector<NamedShape> named_shapes() {
  return {
      {"limbed_body_4", [](const ShapeOptions& o) { return make_limbed_body(4, 0.7, o); }, 2},
      {"quadruped", [](const ShapeOptions& o) { return make_quadruped(o); }, 2},
      {"humanoid", [](const ShapeOptions& o) { return make_humanoid(o); }, 2},
      {"torus", [](const ShapeOptions& o) { return make_torus(0.5, 0.16, o); }, 0},
      {"double_torus", [](const ShapeOptions& o) { return make_double_torus(o); }, -2},
      {"octopus", [](const ShapeOptions& o) { return make_octopus(8, o); }, 2},
      {"stick", [](const ShapeOptions& o) { return make_stick(1.6, 0.08, o); }, 2},
      {"block", [](const ShapeOptions& o) {
         return make_block(Eigen::Vector3d(0.8, 0.5, 0.4), 0.05, o);
       }, 2},
  };
}

}  // namespace

// ---------------------------------------------------------------------------
// Topology of every named shape
// ---------------------------------------------------------------------------

TEST(ProceduralShapesTest, quadruped_is_closed_single_component) {
  expect_closed_shape(make_quadruped(), 2, "quadruped");
}

TEST(ProceduralShapesTest, humanoid_is_closed_single_component) {
  expect_closed_shape(make_humanoid(), 2, "humanoid");
}

TEST(ProceduralShapesTest, humanoid_with_feet_is_closed_and_front_back_asymmetric) {
  const TriangleMesh m = make_humanoid_with_feet();
  expect_closed_shape(m, 2, "humanoid with feet");
  // The feet reach forward (−y) and nothing reaches as far backward.
  const double front = -m.V.col(1).minCoeff(), back = m.V.col(1).maxCoeff();
  EXPECT_GT(front, 0.18);
  EXPECT_LT(back, 0.14);
  // Still mirror-symmetric left/right: the x extent is the same on both sides.
  EXPECT_NEAR(m.V.col(0).maxCoeff(), -m.V.col(0).minCoeff(), 0.02);
}

TEST(ProceduralShapesTest, limbed_body_is_closed_single_component_for_any_limb_count) {
  for (int k : {0, 1, 2, 3, 4, 5, 6, 8, 12})
    expect_closed_shape(make_limbed_body(k), 2, "limbed_body k=" + std::to_string(k));
}

TEST(ProceduralShapesTest, torus_has_euler_characteristic_zero) {
  expect_closed_shape(make_torus(), 0, "torus");
  expect_closed_shape(make_torus(0.4, 0.1), 0, "thin torus");
}

TEST(ProceduralShapesTest, double_torus_has_euler_characteristic_minus_two) {
  expect_closed_shape(make_double_torus(), -2, "double torus");
}

TEST(ProceduralShapesTest, octopus_is_closed_single_component) {
  for (int legs : {2, 5, 8, 12})
    expect_closed_shape(make_octopus(legs), 2, "octopus legs=" + std::to_string(legs));
}

TEST(ProceduralShapesTest, props_are_closed_single_component) {
  expect_closed_shape(make_stick(), 2, "stick");
  expect_closed_shape(make_block(), 2, "block");
  expect_closed_shape(make_block(Eigen::Vector3d(0.3, 0.3, 0.3), 0.0), 2, "sharp cube");
}

TEST(ProceduralShapesTest, default_face_counts_are_moderate) {
  for (const auto& s : named_shapes()) {
    const TriangleMesh m = s.make(ShapeOptions{});
    EXPECT_GE(m.n_faces(), 4000) << s.name;
    EXPECT_LE(m.n_faces(), 35000) << s.name;
  }
}

TEST(ProceduralShapesTest, topology_holds_at_coarse_and_fine_voxel_sizes) {
  for (double h : {0.03, 0.012}) {
    ShapeOptions o;
    o.voxel_size = h;
    for (const auto& s : named_shapes())
      expect_closed_shape(s.make(o), s.euler, s.name + " voxel " + std::to_string(h));
  }
}

TEST(ProceduralShapesTest, no_zero_area_faces_at_any_voxel_size) {
  // Samples that fall exactly on the surface used to give coincident points and zero-area
  // triangles (humanoid at 0.03, quadruped at 0.025), which the topology then sees as holes.
  for (double h : {0.02, 0.025, 0.03, 0.035}) {
    ShapeOptions o;
    o.voxel_size = h;
    for (const auto& s : named_shapes()) {
      const TriangleMesh m = s.make(o);
      int degenerate = 0;
      for (int f = 0; f < m.n_faces(); ++f) {
        const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
        degenerate += (b - a).cross(c - a).norm() < 1e-12;
      }
      EXPECT_EQ(degenerate, 0) << s.name << " voxel " << h;
    }
  }
}

TEST(ProceduralShapesTest, face_count_scales_with_inverse_square_voxel_size) {
  ShapeOptions fine;
  fine.voxel_size = 0.01;
  const double ratio = static_cast<double>(make_torus(0.5, 0.16, fine).n_faces()) /
                       make_torus().n_faces();
  EXPECT_NEAR(ratio, 4.0, 0.4);
}

TEST(ProceduralShapesTest, output_is_deterministic) {
  const TriangleMesh a = make_quadruped(), b = make_quadruped();
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  EXPECT_TRUE(a.V == b.V);
  EXPECT_TRUE(a.F == b.F);
}

/// Components of the faces whose centroid satisfies `pred` (e.g. the limbs beyond a cut).
int components_where(const TriangleMesh& m, const std::function<bool(const Eigen::Vector3d&)>& pred) {
  std::vector<bool> keep(m.n_faces());
  for (int f = 0; f < m.n_faces(); ++f)
    keep[f] = pred((m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0);
  return face_components(m, keep).count;
}

TEST(ProceduralShapesTest, branches_are_separate_where_documented) {
  // Cutting the shapes where only the branches pass must leave one piece per
  // branch: the expected skeleton ends are really there and did not fuse.
  for (int k : {1, 3, 6, 12}) {
    const TriangleMesh m = make_limbed_body(k);
    EXPECT_EQ(components_where(m, [](const Eigen::Vector3d& p) { return std::hypot(p.y(), p.z()) > 0.5; }), k)
        << "limbs, k=" << k;
    EXPECT_EQ(components_where(m, [](const Eigen::Vector3d& p) { return std::abs(p.x()) > 0.4; }), 2)
        << "torso ends, k=" << k;
  }
  const TriangleMesh q = make_quadruped();
  EXPECT_EQ(components_where(q, [](const Eigen::Vector3d& p) { return p.z() < 0.45; }), 4);  // legs
  EXPECT_EQ(components_where(q, [](const Eigen::Vector3d& p) { return p.x() > 0.8; }), 1);   // head
  EXPECT_EQ(components_where(q, [](const Eigen::Vector3d& p) { return p.x() < -0.8; }), 1);  // tail
  const TriangleMesh h = make_humanoid();
  EXPECT_EQ(components_where(h, [](const Eigen::Vector3d& p) { return p.z() < 0.7; }), 2);   // legs
  EXPECT_EQ(components_where(h, [](const Eigen::Vector3d& p) { return std::abs(p.x()) > 0.35; }), 2);  // arms
  EXPECT_EQ(components_where(h, [](const Eigen::Vector3d& p) { return p.z() > 1.6; }), 1);   // head
  for (int legs : {5, 8, 12}) {
    const TriangleMesh o = make_octopus(legs);
    EXPECT_EQ(components_where(o, [](const Eigen::Vector3d& p) { return std::hypot(p.x(), p.y()) > 0.5; }), legs)
        << "octopus legs=" << legs;
  }
}

// ---------------------------------------------------------------------------
// Geometry: extents, symmetry
// ---------------------------------------------------------------------------

TEST(ProceduralShapesTest, humanoid_is_mirror_symmetric_about_x0) {
  const ShapeOptions o;
  const TriangleMesh m = make_humanoid(o);
  const double worst = max_transform_mismatch(
      m, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(-p.x(), p.y(), p.z()); },
      o.voxel_size);
  // The field and the grid are exactly symmetric: mirrored vertices land on vertices.
  EXPECT_LT(worst, 1e-4);
  // Left and right halves really are populated (arms and legs on both sides).
  const Eigen::Vector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  EXPECT_NEAR(lo.x(), -hi.x(), 1e-6);
  EXPECT_GT(hi.x(), 0.65);
}

TEST(ProceduralShapesTest, quadruped_is_mirror_symmetric_about_y0) {
  const ShapeOptions o;
  const TriangleMesh m = make_quadruped(o);
  EXPECT_LT(max_transform_mismatch(
                m, [](const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), -p.y(), p.z()); },
                o.voxel_size),
            1e-4);
}

TEST(ProceduralShapesTest, octopus_legs_are_rotationally_similar) {
  const ShapeOptions o;
  const int legs = 8;
  const TriangleMesh m = make_octopus(legs, o);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.0 * kPi / legs, Eigen::Vector3d::UnitZ()).matrix();
  // The grid is not rotation invariant, so allow about one voxel.
  const double worst = max_transform_mismatch(
      m, [&R](const Eigen::Vector3d& p) { return Eigen::Vector3d(R * p); }, 2.0 * o.voxel_size);
  EXPECT_LT(worst, 1.2 * o.voxel_size);
}

TEST(ProceduralShapesTest, humanoid_extents_match_documentation) {
  const TriangleMesh m = make_humanoid();
  const Eigen::Vector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  EXPECT_NEAR(hi.z(), 1.8, 0.03);      // height
  EXPECT_NEAR(lo.z(), 0.01, 0.02);     // stands on the ground
  EXPECT_NEAR(hi.x(), 0.75, 0.03);     // hands
  EXPECT_LT(hi.y() - lo.y(), 0.35);    // thin front to back
  // The legs are apart: no surface vertex on the x = 0 plane between knees and ankles.
  for (int v = 0; v < m.n_vertices(); ++v)
    if (m.V(v, 2) > 0.1 && m.V(v, 2) < 0.5) EXPECT_GT(std::abs(m.V(v, 0)), 0.05) << "v" << v;
}

TEST(ProceduralShapesTest, limbed_body_has_a_tip_per_limb) {
  const int k = 5;
  const TriangleMesh m = make_limbed_body(k, 0.7);
  const double tip = 0.2 + 0.7 + 0.07;  // torso radius + length + tip radius
  for (int i = 0; i < k; ++i) {
    const double t = 2.0 * kPi * i / k;
    const Eigen::Vector3d d(0.0, std::cos(t), std::sin(t));
    double best = -1e9;
    for (int v = 0; v < m.n_vertices(); ++v) best = std::max(best, m.V.row(v).dot(d.transpose()));
    EXPECT_NEAR(best, tip, 0.02) << "limb " << i;
  }
  const Eigen::Vector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  EXPECT_NEAR(lo.x(), -1.0, 0.02);
  EXPECT_NEAR(hi.x(), 1.0, 0.02);
}

TEST(ProceduralShapesTest, torus_vertices_lie_on_the_torus) {
  const double R = 0.5, r = 0.16;
  const TriangleMesh m = make_torus(R, r);
  double worst = 0.0;
  for (int v = 0; v < m.n_vertices(); ++v) {
    const Eigen::Vector3d p = m.V.row(v).transpose();
    worst = std::max(worst, std::abs(std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r));
  }
  EXPECT_LT(worst, 0.1 * ShapeOptions{}.voxel_size);
}

// ---------------------------------------------------------------------------
// Primitives and the smooth union
// ---------------------------------------------------------------------------

TEST(ProceduralPrimitivesTest, distances_match_analytic_values) {
  const Eigen::Vector3d p(0.3, -0.4, 1.2);
  EXPECT_NEAR(Primitive::sphere({0, 0, 1}, 0.2).distance(p), std::sqrt(0.09 + 0.16 + 0.04) - 0.2,
              1e-12);
  const Primitive cap = Primitive::capsule({0, 0, 0}, {0, 0, 2}, 0.1);
  EXPECT_NEAR(cap.distance(p), 0.5 - 0.1, 1e-12);                              // beside the segment
  EXPECT_NEAR(cap.distance({0, 0, 2.5}), 0.4, 1e-12);                          // beyond an end
  EXPECT_NEAR(cap.distance({0, 0, 1}), -0.1, 1e-12);                           // on the axis
  const Primitive cone = Primitive::capsule({0, 0, 0}, {1, 0, 0}, 0.2, 0.1);  // tapered
  EXPECT_NEAR(cone.distance({-0.5, 0, 0}), 0.3, 1e-12);
  EXPECT_NEAR(cone.distance({1.5, 0, 0}), 0.4, 1e-12);
  // Side: the hull of the end spheres, half-angle asin((0.2 - 0.1) / 1).
  EXPECT_NEAR(cone.distance({0.5, 0.3, 0}), 0.5 * 0.1 + 0.3 * std::sqrt(0.99) - 0.2, 1e-12);
  const Primitive tor = Primitive::torus({0, 0, 0}, {0, 0, 2}, 0.5, 0.1);
  EXPECT_NEAR(tor.distance({0.5, 0, 0}), -0.1, 1e-12);
  EXPECT_NEAR(tor.distance({0, 0, 0}), std::hypot(0.5, 0.0) - 0.1, 1e-12);
  EXPECT_NEAR(tor.distance({0, 0.5, 0.3}), 0.2, 1e-12);
  const Primitive ell = Primitive::ellipsoid({1, 1, 1}, {0.3, 0.3, 0.3});
  EXPECT_NEAR(ell.distance(p + Eigen::Vector3d(1, 1, 0)), (p + Eigen::Vector3d(0, 0, -1)).norm() - 0.3,
              1e-9);
  const Primitive ell2 = Primitive::ellipsoid({0, 0, 0}, {0.5, 0.2, 0.1});
  EXPECT_NEAR(ell2.distance({0.5, 0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(ell2.distance({0, 0.2, 0}), 0.0, 1e-12);
  EXPECT_LT(ell2.distance({0, 0, 0}), 0.0);
  const Primitive box = Primitive::rounded_box({0, 0, 0}, {0.5, 0.3, 0.2}, 0.05);
  EXPECT_NEAR(box.distance({0.7, 0, 0}), 0.2, 1e-12);
  EXPECT_NEAR(box.distance({0, 0, 0}), -0.2, 1e-12);
  EXPECT_NEAR(box.distance({0.5, 0.3, 0.2}),
              std::sqrt(3.0) * 0.05 - 0.05, 1e-12);  // rounded corner
}

TEST(ProceduralPrimitivesTest, bounds_contain_the_primitive) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  const std::vector<Primitive> prims = {
      Primitive::capsule({0, 0, 0}, {1, 0.5, 0}, 0.2, 0.05),
      Primitive::sphere({1, 2, 3}, 0.5),
      Primitive::ellipsoid({0, 1, 0}, {0.5, 0.2, 0.1}, R),
      Primitive::torus({0, 0, 1}, {1, 1, 0}, 0.5, 0.1),
      Primitive::rounded_box({1, 0, 0}, {0.3, 0.2, 0.1}, 0.02, R)};
  for (size_t i = 0; i < prims.size(); ++i) {
    const auto b = prims[i].bounds();
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.01);
    // Sample a shell around the box: every point outside the bounds is outside the shape.
    for (int s = 0; s < 2000; ++s) {
      const Eigen::Vector3d u = (Eigen::Vector3d::Random().array() * 0.5 + 0.5).matrix();
      Eigen::Vector3d q = (b.first - pad) + u.cwiseProduct(b.second - b.first + 2 * pad);
      q[s % 3] = (s / 3) % 2 ? b.first[s % 3] - 0.01 : b.second[s % 3] + 0.01;
      EXPECT_GT(prims[i].distance(q), 0.0) << "primitive " << i;
    }
  }
}

TEST(ProceduralPrimitivesTest, smooth_union_is_order_independent_and_local) {
  std::vector<Primitive> prims = humanoid_primitives();
  std::vector<Primitive> reversed(prims.rbegin(), prims.rend());
  const double k = 0.05;
  for (int s = 0; s < 500; ++s) {
    const Eigen::Vector3d p = Eigen::Vector3d::Random().cwiseProduct(Eigen::Vector3d(0.8, 0.3, 1.0)) +
                              Eigen::Vector3d(0, 0, 1);
    const double a = primitives_distance(prims, p, k), b = primitives_distance(reversed, p, k);
    EXPECT_NEAR(a, b, 1e-12);
    double m = 1e9;
    for (const auto& q : prims) m = std::min(m, q.distance(p));
    EXPECT_LE(a, m + 1e-15);
    EXPECT_DOUBLE_EQ(primitives_distance(prims, p, 0.0), m);
  }
  // Far from any blend the union is the plain minimum.
  const std::vector<Primitive> two = {Primitive::sphere({0, 0, 0}, 0.2), Primitive::sphere({2, 0, 0}, 0.2)};
  EXPECT_DOUBLE_EQ(primitives_distance(two, {0.3, 0, 0}, k), 0.1);
  // Where two fields are equal the blend subtracts k/4.
  EXPECT_NEAR(primitives_distance(two, {1, 0, 0}, k), 0.8 - k / 4, 1e-12);
}

TEST(ProceduralPrimitivesTest, disjoint_primitives_give_several_components) {
  const TriangleMesh m = mesh_from_primitives(
      {Primitive::sphere({0, 0, 0}, 0.3), Primitive::sphere({1, 0, 0}, 0.3),
       Primitive::capsule({0, 1, 0}, {1, 1, 0}, 0.1)});
  const Topo t = topo(m);
  EXPECT_EQ(t.n_components, 3);
  EXPECT_EQ(t.n_boundary, 0);
  EXPECT_EQ(t.n_nonmanifold, 0);
  EXPECT_EQ(t.euler, 6);
  EXPECT_NEAR(mesh_signed_volume(m), 2 * 4.0 / 3.0 * kPi * 0.027 + kPi * 0.01 * 1.0 +
                                         4.0 / 3.0 * kPi * 0.001,
              0.01);
}

TEST(ProceduralPrimitivesTest, invalid_arguments_throw) {
  EXPECT_THROW(make_limbed_body(-1), InvalidInputError);
  EXPECT_THROW(make_limbed_body(13), InvalidInputError);
  EXPECT_THROW(make_limbed_body(3, 0.0), InvalidInputError);
  EXPECT_THROW(make_torus(0.2, 0.3), InvalidInputError);
  EXPECT_THROW(make_torus(0.5, 0.0), InvalidInputError);
  EXPECT_THROW(make_octopus(1), InvalidInputError);
  EXPECT_THROW(make_stick(0.1, 0.1), InvalidInputError);
  EXPECT_THROW(make_block(Eigen::Vector3d(0.1, 0.5, 0.5), 0.06), InvalidInputError);
  EXPECT_THROW(mesh_from_primitives({}), InvalidInputError);
  ShapeOptions bad;
  bad.voxel_size = 0.0;
  EXPECT_THROW(make_humanoid(bad), InvalidInputError);
  bad.voxel_size = 1e-5;  // would need ~10^15 samples
  EXPECT_THROW(make_humanoid(bad), InvalidInputError);
  EXPECT_THROW(mesh_from_primitives({Primitive::sphere({0, 0, 0}, -1.0)}), InvalidInputError);
  EXPECT_THROW(mesh_from_primitives({Primitive::sphere({0, NAN, 0}, 1.0)}), InvalidInputError);
}

// ---------------------------------------------------------------------------
// Mesh helpers
// ---------------------------------------------------------------------------

TEST(ProceduralHelpersTest, merge_meshes_offsets_indices_and_polygons) {
  const TriangleMesh a = make_icosphere(1), b = make_stick();
  TriangleMesh c = make_icosphere(0);
  c.face_polygon.clear();  // counts each face as a polygon
  const TriangleMesh m = merge_meshes({a, b, c});
  ASSERT_EQ(m.n_vertices(), a.n_vertices() + b.n_vertices() + c.n_vertices());
  ASSERT_EQ(m.n_faces(), a.n_faces() + b.n_faces() + c.n_faces());
  EXPECT_TRUE(m.V.topRows(a.n_vertices()) == a.V);
  EXPECT_TRUE(m.F.row(a.n_faces()) == (b.F.row(0).array() + a.n_vertices()).matrix());
  EXPECT_EQ(m.F.maxCoeff(), m.n_vertices() - 1);
  EXPECT_EQ(face_components(m).count, 3);
  ASSERT_EQ(static_cast<int>(m.face_polygon.size()), m.n_faces());
  EXPECT_EQ(m.face_polygon[a.n_faces()], a.n_faces());  // polygon ids stay unique
  EXPECT_EQ(m.face_polygon.back(), a.n_faces() + b.n_faces() + c.n_faces() - 1);
  EXPECT_EQ(merge_meshes({}).n_faces(), 0);
}

TEST(ProceduralHelpersTest, remove_faces_punches_holes) {
  const TriangleMesh s = make_icosphere(3);
  const std::vector<int> hole = faces_within(s, Eigen::Vector3d(0, 0, 1), 0.3);
  ASSERT_GT(hole.size(), 3u);
  for (size_t i = 1; i < hole.size(); ++i) EXPECT_LT(hole[i - 1], hole[i]);
  const TriangleMesh m = remove_faces(s, hole);
  EXPECT_EQ(m.n_vertices(), s.n_vertices());  // vertex ids unchanged
  EXPECT_EQ(m.n_faces(), s.n_faces() - static_cast<int>(hole.size()));
  EXPECT_GT(topo(m).n_boundary, 0);
  EXPECT_EQ(topo(m).n_nonmanifold, 0);
  // face_polygon follows the kept faces.
  EXPECT_EQ(m.face_polygon.front(), 0);
  EXPECT_TRUE(m.F.row(0) == s.F.row(0));
  // Predicate form: remove all faces with a centroid above z = 0.5.
  const TriangleMesh cap = remove_faces(s, [&s](int f) {
    return (s.V(s.F(f, 0), 2) + s.V(s.F(f, 1), 2) + s.V(s.F(f, 2), 2)) / 3.0 > 0.5;
  });
  EXPECT_LT(cap.n_faces(), s.n_faces());
  EXPECT_GT(topo(cap).n_boundary, 0);
  // Out-of-range and duplicate ids are ignored.
  EXPECT_EQ(remove_faces(s, {-1, 0, 0, s.n_faces()}).n_faces(), s.n_faces() - 1);
}

TEST(ProceduralHelpersTest, signed_volume_of_an_icosphere) {
  TriangleMesh s = make_icosphere(4);
  EXPECT_NEAR(mesh_signed_volume(s), 4.0 / 3.0 * kPi, 0.01);
  for (int f = 0; f < s.n_faces(); ++f) std::swap(s.F(f, 1), s.F(f, 2));
  EXPECT_NEAR(mesh_signed_volume(s), -4.0 / 3.0 * kPi, 0.01);
}
