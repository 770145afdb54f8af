// Tests of the fuzzy-geodesic intersection configuration and the ICD
// (symcorr/voting/intersection_configuration.h).
//
// Tolerances were set from measured values (printed by the tests and quoted in
// the comments) with a margin, so that a regression makes them fail.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "helpers.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/point_index.h"
#include "symcorr/geodesics/heat_method.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/shapes/primitives.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/voting/incremental_icd.h"
#include "symcorr/voting/intersection_configuration.h"

namespace symcorr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
using Matches = std::vector<std::pair<int, int>>;

// ---------------------------------------------------------------------------
// Fixtures: a humanoid and a re-posed copy with the same 11 labelled points.
// ---------------------------------------------------------------------------

/// Point labels (index = point id).
enum Label { kHead, kHandR, kHandL, kFootR, kFootL, kElbowR, kElbowL, kKneeR, kKneeL, kChest, kBack, kNumLabels };

/// Posing of `humanoid_primitives()`: the +x arm raised at the shoulder from 35° below to 35°
/// above horizontal, the −x leg swung backwards by 30° at the hip. Both are rigid motions of
/// one limb about its joint, i.e. near-isometric (only the blended joint region stretches).
struct Pose {
  bool posed = false;
  Eigen::Vector3d shoulder{0.2, 0.0, 1.45}, hip{-0.09, 0.0, 0.92};
  Eigen::Matrix3d arm = Eigen::Matrix3d::Identity(), leg = Eigen::Matrix3d::Identity();
  explicit Pose(bool p) : posed(p) {
    if (!p) return;
    arm = Eigen::AngleAxisd(-70.0 * kPi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    leg = Eigen::AngleAxisd(30.0 * kPi / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }
  Eigen::Vector3d arm_point(const Eigen::Vector3d& x) const { return shoulder + arm * (x - shoulder); }
  Eigen::Vector3d leg_point(const Eigen::Vector3d& x) const { return hip + leg * (x - hip); }
};

std::vector<Primitive> posed_humanoid_primitives(const Pose& pose) {
  std::vector<Primitive> prims = humanoid_primitives();
  // Order in humanoid_primitives(): chest, abdomen, hips, neck, head, then per side (+1, −1) arm, leg.
  Primitive& arm_r = prims[5];
  Primitive& leg_l = prims[8];
  EXPECT_GT(arm_r.a.x(), 0.0);
  EXPECT_LT(leg_l.a.x(), 0.0);
  arm_r.a = pose.arm_point(arm_r.a);
  arm_r.b = pose.arm_point(arm_r.b);
  leg_l.a = pose.leg_point(leg_l.a);
  leg_l.b = pose.leg_point(leg_l.b);
  return prims;
}

/// The labelled points of the (posed) humanoid in world coordinates.
std::vector<Eigen::Vector3d> humanoid_points(const Pose& pose) {
  const double c = std::cos(35.0 * kPi / 180.0), s = std::sin(35.0 * kPi / 180.0);
  const Eigen::Vector3d sr(0.2, 0, 1.45), sl(-0.2, 0, 1.45), dr(c, 0, -s), dl(-c, 0, -s);
  std::vector<Eigen::Vector3d> p(kNumLabels);
  p[kHead] = {0, 0, 1.815};
  p[kHandR] = pose.arm_point(sr + 0.66 * dr);
  p[kHandL] = sl + 0.66 * dl;
  p[kFootR] = {0.2, 0, 0.01};
  p[kFootL] = pose.leg_point({-0.2, 0, 0.01});
  p[kElbowR] = pose.arm_point(sr + 0.31 * dr + 0.05 * Eigen::Vector3d(s, 0, c));
  p[kElbowL] = sl + 0.31 * dl + 0.05 * Eigen::Vector3d(-s, 0, c);
  p[kKneeR] = {0.145, -0.065, 0.49};
  p[kKneeL] = pose.leg_point({-0.145, -0.065, 0.49});
  p[kChest] = {0, -0.12, 1.3};
  p[kBack] = {0, 0.125, 1.05};
  return p;
}

struct Shape {
  TriangleMesh mesh;
  std::vector<int> points;  // vertex ids
  Eigen::MatrixXd D;        // #V × m heat-method distances
};

Shape make_shape(TriangleMesh mesh, const std::vector<Eigen::Vector3d>& where) {
  Shape sh;
  sh.mesh = std::move(mesh);
  PointIndex index(sh.mesh.V);
  for (const auto& q : where) sh.points.push_back(index.nearest(q));
  sh.D = HeatMethodSolver(sh.mesh).distances(sh.points);
  return sh;
}

Shape humanoid_shape(bool posed, double voxel = 0.02) {
  const Pose pose(posed);
  ShapeOptions so;
  so.voxel_size = voxel;
  return make_shape(mesh_from_primitives(posed_humanoid_primitives(pose), so), humanoid_points(pose));
}

/// Shared shapes (built once: the heat solves dominate the suite's run time).
const Shape& rest() {
  static const Shape s = humanoid_shape(false);
  return s;
}
const Shape& posed() {
  static const Shape s = humanoid_shape(true);
  return s;
}

Matches identity(int n) {
  Matches m;
  for (int i = 0; i < n; ++i) m.emplace_back(i, i);
  return m;
}

/// Identity with two target points exchanged.
Matches swapped(int n, int a, int b) {
  Matches m = identity(n);
  m[a].second = b;
  m[b].second = a;
  return m;
}

double max_entry(const IntersectionConfiguration& ic) {
  double mx = 0.0;
  for (double v : ic.table()) mx = std::max(mx, v);
  return mx;
}

/// Brute-force reference straight from Definitions 3.1–3.3 (no Gram matrix, no factoring):
/// lumped areas computed here, d(p,q) = min over positive-area vertices of d(x,p) + d(x,q).
double reference_entry(const TriangleMesh& mesh, const Eigen::MatrixXd& D, double sigma_ratio, double p, int i,
                       int j, int k, int l) {
  Eigen::VectorXd area = Eigen::VectorXd::Zero(mesh.n_vertices());
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const double t = 0.5 * (b - a).cross(c - a).norm();
    for (int q = 0; q < 3; ++q) area[mesh.F(f, q)] += t / 3.0;
  }
  const double A = area.sum(), sigma = sigma_ratio * std::sqrt(A);
  auto dpq = [&](int a, int b) {
    double best = kInf;
    for (int v = 0; v < mesh.n_vertices(); ++v)
      if (area[v] > 0) best = std::min(best, D(v, a) + D(v, b));
    return best;
  };
  const double dij = dpq(i, j), dkl = dpq(k, l);
  double sum = 0.0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    if (!(area[v] > 0)) continue;
    const double g1 = std::isfinite(dij) ? std::exp(-(D(v, i) + D(v, j) - dij) / sigma) : 0.0;
    const double g2 = std::isfinite(dkl) ? std::exp(-(D(v, k) + D(v, l) - dkl) / sigma) : 0.0;
    sum += area[v] / A * std::pow(g1 * g2, p);
  }
  return std::pow(sum, 1.0 / p);
}

ICOptions dense_options() {
  ICOptions o;
  o.max_samples = 0;
  return o;
}

// ---------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------

TEST(IntersectionConfigurationTest, identity_correspondence_has_zero_distance) {
  const Shape& s = rest();
  const IntersectionConfiguration ic(s.mesh, s.D);
  const IntersectionConfiguration again(s.mesh, s.D);  // determinism: bit-identical table
  EXPECT_EQ(ic.table(), again.table());
  EXPECT_EQ(ic.size(), kNumLabels);
  const Matches id = identity(kNumLabels);
  EXPECT_EQ(intersection_configuration_distance(ic, ic, id), 0.0);
  EXPECT_EQ(intersection_configuration_distance(ic, again, id), 0.0);
  EXPECT_EQ(icd_normalized(ic, ic, id), 0.0);
  EXPECT_EQ(icd_increment(ic, ic, Matches(id.begin(), id.end() - 1), id.back()), 0.0);
  EXPECT_EQ(intersection_configuration_distance(ic, ic, {}), 0.0);
  EXPECT_EQ(icd_normalized(ic, ic, {}), 0.0);
  // ...and any non-trivial permutation is not free.
  EXPECT_GT(intersection_configuration_distance(ic, ic, swapped(kNumLabels, kHead, kFootR)), 0.0);
}

TEST(IntersectionConfigurationTest, table_matches_brute_force_definition) {
  const Shape& s = rest();
  for (double p : {1.0, 2.0, 3.0}) {
    ICOptions o = dense_options();
    o.p = p;
    const IntersectionConfiguration ic(s.mesh, s.D, o);
    EXPECT_EQ(ic.n_samples(), s.mesh.n_vertices());
    const int quads[][4] = {{kHead, kFootR, kHandR, kHandL}, {kHandR, kFootL, kHandL, kFootR},
                            {kHead, kFootL, kChest, kChest}, {kElbowR, kElbowR, kElbowR, kElbowR},
                            {kHandR, kHandL, kHandR, kHandL}, {kKneeR, kHead, kKneeR, kBack},
                            {kHandR, kElbowR, kFootL, kKneeL}};
    for (const auto& q : quads) {
      const double ref = reference_entry(s.mesh, s.D, o.sigma_ratio, p, q[0], q[1], q[2], q[3]);
      const double got = ic(q[0], q[1], q[2], q[3]);
      EXPECT_NEAR(got, ref, 1e-9 * std::max(ref, 1e-12)) << "p " << p << " (" << q[0] << q[1] << q[2] << q[3] << ")";
    }
    // Fuzzy geodesics are ≤ 1, so IC ≤ ‖1‖_p = 1 (area-normalized), and > 0 on one component.
    for (double v : ic.table()) {
      EXPECT_GT(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
  }
  // Degenerate entries follow the same formula: a point's fuzzy ball meets the geodesics through
  // it much more than a far one (the elbow lies on the hand–head rope, the foot does not).
  const IntersectionConfiguration ic(s.mesh, s.D);
  EXPECT_GT(ic(kElbowR, kElbowR, kHandR, kHead), 5.0 * ic(kFootL, kFootL, kHandR, kHead));
  EXPECT_NEAR(ic.point_distance(kHead, kHead), 0.0, 1e-12);
  EXPECT_NEAR(ic.point_distance(kHead, kFootR) * std::sqrt(ic.area()), s.D(s.points[kFootR], kHead),
              0.02 * s.D(s.points[kFootR], kHead));
}

TEST(IntersectionConfigurationTest, symmetric_entries_are_equal) {
  const Shape& s = rest();
  const IntersectionConfiguration ic(s.mesh, s.D);
  const int m = ic.size();
  const int npairs = m * (m + 1) / 2;
  EXPECT_EQ(ic.table().size(), static_cast<std::size_t>(npairs) * (npairs + 1) / 2);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        for (int l = 0; l < m; ++l) {
          const double v = ic(i, j, k, l);
          ASSERT_EQ(v, ic(j, i, k, l));
          ASSERT_EQ(v, ic(i, j, l, k));
          ASSERT_EQ(v, ic(k, l, i, j));
          ASSERT_EQ(v, ic(l, k, j, i));
        }
  // The reference is symmetric too (pair ↔ pair), so this is not only the storage's doing.
  const double a = reference_entry(s.mesh, s.D, 0.1, 2.0, kHandR, kFootL, kHead, kKneeR);
  const double b = reference_entry(s.mesh, s.D, 0.1, 2.0, kKneeR, kHead, kFootL, kHandR);
  EXPECT_NEAR(a, b, 1e-12 * a);
}

TEST(IntersectionConfigurationTest, scaled_rotated_mesh_gives_same_table) {
  const Shape& s = rest();
  TriangleMesh big = s.mesh;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(3.0, -1.5, 20.0);
  for (int v = 0; v < big.n_vertices(); ++v) big.V.row(v) = 10.0 * big.V.row(v) * R.transpose() + t;
  const Eigen::MatrixXd Dbig = HeatMethodSolver(big).distances(s.points);

  for (int max_samples : {0, 1500}) {  // dense, and the subsampled path (#V ≈ 6.6k)
    ICOptions o;
    o.max_samples = max_samples;
    const IntersectionConfiguration a(s.mesh, s.D, o), b(big, Dbig, o);
    EXPECT_NEAR(b.area() / a.area(), 100.0, 1e-9);
    EXPECT_NEAR(b.sigma() / a.sigma(), 10.0, 1e-9);
    ASSERT_EQ(a.n_samples(), b.n_samples());
    if (max_samples > 0) {
      EXPECT_LE(a.n_samples(), max_samples);
    }
    double worst = 0.0;
    for (std::size_t e = 0; e < a.table().size(); ++e)
      worst = std::max(worst, std::abs(a.table()[e] - b.table()[e]));
    const double rel = worst / max_entry(a);
    std::cout << "[ scale x10 + rotation, max_samples " << max_samples << " ] samples " << a.n_samples()
              << ", max |table difference| / max entry = " << rel << "\n";
    // measured 1.5e-12 (dense) and 1.5e-12 (subsampled: the patches are identical)
    EXPECT_LT(rel, 1e-6);
    EXPECT_LT(icd_normalized(a, b, identity(kNumLabels)), 1e-9 * max_entry(a));
  }
}

TEST(IntersectionConfigurationTest, isometric_pose_change_keeps_true_correspondence_cheap) {
  const Shape& a = rest();
  const Shape& b = posed();
  const IntersectionConfiguration ia(a.mesh, a.D), ib(b.mesh, b.D);
  const double truth = icd_normalized(ia, ib, identity(kNumLabels));
  const double head_foot = icd_normalized(ia, ib, swapped(kNumLabels, kHead, kFootR));
  const double hand_foot = icd_normalized(ia, ib, swapped(kNumLabels, kHandR, kFootL));
  const double elbow_knee = icd_normalized(ia, ib, swapped(kNumLabels, kElbowL, kKneeL));
  // Same shape at another resolution (0.015 voxels): a pure discretization change.
  const Shape fine = humanoid_shape(false, 0.015);
  const IntersectionConfiguration ifine(fine.mesh, fine.D);
  const double resolution = icd_normalized(ia, ifine, identity(kNumLabels));
  std::cout << "[ humanoid rest -> posed ] icd_normalized: true " << truth << ", head<->foot " << head_foot
            << ", hand<->foot " << hand_foot << ", elbow<->knee " << elbow_knee << "; rest voxel 0.02 -> 0.015: "
            << resolution << " (max entry " << max_entry(ia) << ")\n";
  // measured: true 8.7e-3 (1.7 % of the largest entry 0.51), head<->foot 5.5e-2 (6.3x),
  // hand<->foot 5.3e-2 (6.1x), elbow<->knee 5.1e-2 (5.9x), resolution change 3.3e-3 (0.38x)
  EXPECT_LT(truth, 0.03 * max_entry(ia));
  EXPECT_GT(head_foot, 4.0 * truth);
  EXPECT_GT(hand_foot, 4.0 * truth);
  EXPECT_GT(elbow_knee, 3.0 * truth);
  EXPECT_LT(resolution, 0.6 * truth);

  // Scoring one more match given the others (as a depth-first search does): the true partner of
  // every point has the smallest increment among all candidates except the mirror partner
  // (the humanoid is left/right symmetric, so with few anchors the mirror image ties).
  const int mirror[kNumLabels] = {kHead, kHandL, kHandR, kFootL, kFootR, kElbowL, kElbowR, kKneeL, kKneeR, kChest, kBack};
  for (int i = 0; i < kNumLabels; ++i) {
    Matches ctx;
    for (int k = 0; k < kNumLabels; ++k)
      if (k != i) ctx.emplace_back(k, k);
    const double right = icd_increment(ia, ib, ctx, {i, i});
    for (int j = 0; j < kNumLabels; ++j) {
      if (j == i || j == mirror[i]) continue;
      EXPECT_LT(right, icd_increment(ia, ib, ctx, {i, j})) << "point " << i << " candidate " << j;
    }
  }
}

TEST(IntersectionConfigurationTest, subsampled_table_agrees_with_dense_reference) {
  const Shape fine = humanoid_shape(false, 0.012);  // ~18k vertices
  const IntersectionConfiguration dense(fine.mesh, fine.D, dense_options());
  const IntersectionConfiguration pose_pair_ref(posed().mesh, posed().D, dense_options());
  const double mx = max_entry(dense);
  for (int max_samples : {1000, 3000, 6000}) {
    ICOptions o;
    o.max_samples = max_samples;
    const IntersectionConfiguration sub(fine.mesh, fine.D, o);
    EXPECT_LE(sub.n_samples(), max_samples);
    EXPECT_GE(sub.n_samples(), max_samples / 2);
    double worst = 0.0, num = 0.0, den = 0.0;
    for (std::size_t e = 0; e < sub.table().size(); ++e) {
      const double d = sub.table()[e] - dense.table()[e];
      worst = std::max(worst, std::abs(d));
      num += d * d;
      den += dense.table()[e] * dense.table()[e];
    }
    const double icd = icd_normalized(sub, dense, identity(kNumLabels));
    std::cout << "[ subsample " << max_samples << " of " << fine.mesh.n_vertices() << " vertices ] samples "
              << sub.n_samples() << ": max |error| / max entry " << worst / mx << ", relative Frobenius "
              << std::sqrt(num / den) << ", icd_normalized(sub, dense) / max entry " << icd / mx << "\n";
    // measured (1000 / 3000 / 6000 → 968 / 2734 / 5031 samples): max error 0.53 / 0.46 / 0.16 % of
    // the largest entry, relative Frobenius error 0.20 / 0.16 / 0.14 %, ICD(sub, dense) 3e-4·max
    const double bound = max_samples >= 6000 ? 0.004 : max_samples >= 3000 ? 0.008 : 0.012;
    EXPECT_LT(worst / mx, bound);
    EXPECT_LT(std::sqrt(num / den), 0.004);
    // The quadrature error is far below the ICD of a true pose change (~1e-3 here).
    EXPECT_LT(icd, 0.1 * icd_normalized(dense, pose_pair_ref, identity(kNumLabels)));
  }
}

TEST(IntersectionConfigurationTest, bounded_icd_is_exact_below_the_bound_and_above_it_otherwise) {
  const Shape& a = rest();
  const Shape& b = posed();
  const IntersectionConfiguration ia(a.mesh, a.D), ib(b.mesh, b.D);
  const Matches mt = {{kHead, kHead}, {kHandR, kHandL}, {kFootL, kFootR}, {kChest, kChest}, {kKneeR, kKneeR}};
  const double exact = icd_normalized(ia, ib, mt);
  ASSERT_GT(exact, 0.0);
  EXPECT_EQ(icd_normalized_below(ia, ib, mt, kInf), exact);
  EXPECT_EQ(icd_normalized_below(ia, ib, mt, 2.0 * exact), exact);
  for (double f : {0.0, 0.1, 0.5, 0.99}) EXPECT_GT(icd_normalized_below(ia, ib, mt, f * exact), f * exact) << f;
  EXPECT_EQ(icd_normalized_below(ia, ib, {}, 0.0), 0.0);
  // The search scores a path by summing the increments of its prefixes (pointer overload).
  double sum = 0.0;
  for (std::size_t i = 0; i < mt.size(); ++i) sum += icd_increment(ia, ib, mt.data(), i, mt[i]);
  EXPECT_NEAR(sum, intersection_configuration_distance(ia, ib, mt), 1e-12 * sum);
  EXPECT_THROW(icd_normalized_below(ia, ib, {{kNumLabels + 5, 0}}, 1.0), InvalidInputError);
}

// The tables of the rest and posed shapes with or without degenerate terms.
struct RestPosedTables {
  static ICOptions options(bool degenerate) {
    ICOptions o;
    o.include_degenerate = degenerate;
    return o;
  }
  explicit RestPosedTables(bool degenerate)
      : rest_table(rest().mesh, rest().D, options(degenerate)), posed_table(posed().mesh, posed().D, options(degenerate)) {}
  IntersectionConfiguration rest_table, posed_table;
};

TEST(IntersectionConfigurationTest, icd_is_the_ordered_quadruple_sum_and_increment_is_its_difference) {
  for (bool degenerate : {true, false}) {
    const RestPosedTables tables(degenerate);
    const IntersectionConfiguration& ia = tables.rest_table;
    const IntersectionConfiguration& ib = tables.posed_table;
    // A partial, non-identity correspondence with a repeated target (allowed).
    const Matches mt = {{kHead, kHead}, {kHandR, kHandL}, {kFootL, kFootR}, {kChest, kChest}, {kKneeR, kKneeR},
                        {kBack, kChest}};
    double brute = 0.0;
    long long terms = 0;
    const int n = static_cast<int>(mt.size());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          for (int l = 0; l < n; ++l) {
            if (!degenerate && (i == j || k == l)) continue;
            brute += std::abs(ia(mt[i].first, mt[j].first, mt[k].first, mt[l].first) -
                              ib(mt[i].second, mt[j].second, mt[k].second, mt[l].second));
            ++terms;
          }
    const double icd = intersection_configuration_distance(ia, ib, mt);
    EXPECT_NEAR(icd, brute, 1e-12 * brute);
    EXPECT_NEAR(icd_normalized(ia, ib, mt), brute / terms, 1e-12 * brute / terms);
    // The order of the matches does not matter, repeated source indices neither (other code path).
    Matches shuffled(mt.rbegin(), mt.rend());
    EXPECT_NEAR(intersection_configuration_distance(ia, ib, shuffled), icd, 1e-12 * icd);
    Matches repeated = mt;
    repeated.emplace_back(kHead, kFootL);
    double brute_rep = 0.0;
    const int nr = static_cast<int>(repeated.size());
    for (int i = 0; i < nr; ++i)
      for (int j = 0; j < nr; ++j)
        for (int k = 0; k < nr; ++k)
          for (int l = 0; l < nr; ++l) {
            if (!degenerate && (i == j || k == l)) continue;
            brute_rep += std::abs(ia(repeated[i].first, repeated[j].first, repeated[k].first, repeated[l].first) -
                                  ib(repeated[i].second, repeated[j].second, repeated[k].second, repeated[l].second));
          }
    EXPECT_NEAR(intersection_configuration_distance(ia, ib, repeated), brute_rep, 1e-12 * brute_rep);

    // Increments add up to the total and never decrease it.
    Matches so_far;
    double running = 0.0;
    for (const auto& next : mt) {
      const double inc = icd_increment(ia, ib, so_far, next);
      EXPECT_GE(inc, 0.0);
      const double before = intersection_configuration_distance(ia, ib, so_far);
      so_far.push_back(next);
      const double after = intersection_configuration_distance(ia, ib, so_far);
      EXPECT_NEAR(inc, after - before, 1e-12 * std::max(after, 1e-30));
      running += inc;
    }
    EXPECT_NEAR(running, icd, 1e-12 * icd);
  }
  // Large match lists (> 64, the no-allocation limit) take the heap path and agree as well.
  const IntersectionConfiguration ia(rest().mesh, rest().D);
  Matches many;
  for (int r = 0; r < 70; ++r) many.emplace_back(r % kNumLabels, (r * 7 + 3) % kNumLabels);
  const Matches head(many.begin(), many.begin() + 69);
  EXPECT_NEAR(intersection_configuration_distance(ia, ia, many) - intersection_configuration_distance(ia, ia, head),
              icd_increment(ia, ia, head, many.back()), 1e-9 * intersection_configuration_distance(ia, ia, many));
}

TEST(IntersectionConfigurationTest, infinite_distances_give_zero_fuzzy_geodesics_not_nan) {
  TriangleMesh b = make_icosphere(3, 1.0);
  for (int v = 0; v < b.n_vertices(); ++v) b.V(v, 0) += 3.0;
  const TriangleMesh two = merge_meshes({make_icosphere(3, 1.0), b});
  const int nA = make_icosphere(3, 1.0).n_vertices();
  // points 0..2 on the first sphere, point 3 on the second
  const std::vector<int> pts = {0, 5, 40, nA + 7};
  const Eigen::MatrixXd D = HeatMethodSolver(two).distances(pts);
  ASSERT_TRUE(std::isinf(D(nA + 1, 0)));  // the heat method reports +inf across components
  for (int max_samples : {0, 300}) {
    ICOptions o;
    o.max_samples = max_samples;
    const IntersectionConfiguration ic(two, D, o);
    for (double v : ic.table()) ASSERT_TRUE(std::isfinite(v));
    EXPECT_TRUE(std::isinf(ic.point_distance(0, 3)));
    EXPECT_EQ(ic(0, 3, 0, 3), 0.0);        // no geodesic between the components
    EXPECT_EQ(ic(0, 3, 1, 2), 0.0);
    EXPECT_EQ(ic(0, 1, 3, 3), 0.0);        // ropes on different spheres do not meet
    EXPECT_GT(ic(0, 1, 0, 2), 0.0);        // same sphere: they do
    EXPECT_GT(ic(3, 3, 3, 3), 0.0);        // the lone point's fuzzy ball
    const double icd = intersection_configuration_distance(ic, ic, {{0, 1}, {1, 0}, {2, 2}, {3, 3}});
    EXPECT_TRUE(std::isfinite(icd));
    EXPECT_GT(icd, 0.0);
  }
  // +inf on part of one component (e.g. a caller's cut-off) is fine as well.
  Eigen::MatrixXd Dcut = D;
  for (int v = 0; v < nA; v += 3) Dcut(v, 1) = kInf;
  const IntersectionConfiguration cut(two, Dcut, dense_options());
  for (double v : cut.table()) ASSERT_TRUE(std::isfinite(v));
}

TEST(IntersectionConfigurationTest, invalid_input_throws) {
  const Shape& s = rest();
  const IntersectionConfiguration ic(s.mesh, s.D);
  // distance matrix
  EXPECT_THROW(IntersectionConfiguration(s.mesh, s.D.topRows(s.D.rows() - 1)), InvalidInputError);
  EXPECT_THROW(IntersectionConfiguration(s.mesh, Eigen::MatrixXd(s.mesh.n_vertices(), 0)), InvalidInputError);
  EXPECT_THROW(IntersectionConfiguration(s.mesh, Eigen::MatrixXd::Ones(s.mesh.n_vertices(), 65)), InvalidInputError);
  Eigen::MatrixXd bad = s.D;
  bad(17, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(IntersectionConfiguration(s.mesh, bad), InvalidInputError);
  bad = s.D;
  bad(3, 0) = -0.5;
  EXPECT_THROW(IntersectionConfiguration(s.mesh, bad), InvalidInputError);
  bad(3, 0) = -kInf;
  EXPECT_THROW(IntersectionConfiguration(s.mesh, bad), InvalidInputError);
  // mesh
  TriangleMesh m = s.mesh;
  m.F(5, 1) = m.n_vertices();
  EXPECT_THROW(IntersectionConfiguration(m, s.D), InvalidInputError);
  m = s.mesh;
  m.V(m.F(0, 0), 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(IntersectionConfiguration(m, s.D), InvalidInputError);
  m = s.mesh;
  m.F.resize(0, 3);
  EXPECT_THROW(IntersectionConfiguration(m, s.D), InvalidInputError);
  // options
  for (double sr : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    ICOptions o;
    o.sigma_ratio = sr;
    EXPECT_THROW(IntersectionConfiguration(s.mesh, s.D, o), InvalidInputError);
  }
  for (double p : {0.5, kInf}) {
    ICOptions o;
    o.p = p;
    EXPECT_THROW(IntersectionConfiguration(s.mesh, s.D, o), InvalidInputError);
  }
  ICOptions neg;
  neg.max_samples = -1;
  EXPECT_THROW(IntersectionConfiguration(s.mesh, s.D, neg), InvalidInputError);
  // indices
  EXPECT_THROW(ic(0, 0, 0, kNumLabels), InvalidInputError);
  EXPECT_THROW(ic(-1, 0, 0, 0), InvalidInputError);
  EXPECT_THROW(ic.point_distance(0, kNumLabels), InvalidInputError);
  EXPECT_THROW(intersection_configuration_distance(ic, ic, {{0, 0}, {kNumLabels, 1}}), InvalidInputError);
  EXPECT_THROW(icd_normalized(ic, ic, {{0, -1}}), InvalidInputError);
  EXPECT_THROW(icd_increment(ic, ic, {{0, 0}}, {1, kNumLabels}), InvalidInputError);
  EXPECT_THROW(icd_increment(ic, ic, {{0, 99}}, {1, 1}), InvalidInputError);
  // tables built with different parameters cannot be compared
  ICOptions other;
  other.sigma_ratio = 0.05;
  const IntersectionConfiguration ic2(s.mesh, s.D, other);
  EXPECT_THROW(intersection_configuration_distance(ic, ic2, identity(3)), InvalidInputError);
  ICOptions nodeg;
  nodeg.include_degenerate = false;
  const IntersectionConfiguration ic3(s.mesh, s.D, nodeg);
  EXPECT_THROW(icd_increment(ic, ic3, identity(3), {4, 4}), InvalidInputError);
  // a different max_samples is fine (same quantity, other quadrature)
  ICOptions fewer;
  fewer.max_samples = 1000;
  const IntersectionConfiguration ic4(s.mesh, s.D, fewer);
  EXPECT_NO_THROW(intersection_configuration_distance(ic, ic4, identity(kNumLabels)));
}

TEST(IntersectionConfigurationTest, tosca_pose_pair_landmarks_prefer_true_matches) {
  if (!test::has_data()) GTEST_SKIP() << "benchmark data not found at " << test::data_dir();
  const std::string dir = test::data_dir() + "/tosca/";
  const TriangleMesh a = read_mesh(dir + "cat0.off"), b = read_mesh(dir + "cat1.off");
  const std::vector<int> lm = test::read_landmark_ids(dir + "corrs/cat.pid");
  ASSERT_EQ(lm.size(), 21u);
  const IntersectionConfiguration ia(a, HeatMethodSolver(a).distances(lm));
  const IntersectionConfiguration ib(b, HeatMethodSolver(b).distances(lm));
  const int n = static_cast<int>(lm.size());
  const double truth = icd_normalized(ia, ib, identity(n));
  // Landmarks (cat.info): 0 tip of head, 5/7/9/11 leg tips, 12 centre of body (upper), 13 tail junction.
  const double head_leg = icd_normalized(ia, ib, swapped(n, 0, 7));
  const double leg_body = icd_normalized(ia, ib, swapped(n, 5, 12));
  const double head_tail = icd_normalized(ia, ib, swapped(n, 0, 13));
  // With every other landmark matched, the true partner has the smallest increment.
  int top1 = 0;
  for (int i = 0; i < n; ++i) {
    Matches ctx;
    for (int k = 0; k < n; ++k)
      if (k != i) ctx.emplace_back(k, k);
    int best = -1;
    double best_v = kInf;
    for (int j = 0; j < n; ++j) {
      const double v = icd_increment(ia, ib, ctx, {i, j});
      if (v < best_v) {
        best_v = v;
        best = j;
      }
    }
    top1 += best == i;
  }
  std::cout << "[ TOSCA cat0 -> cat1, 21 landmarks ] icd_normalized: true " << truth << ", head<->hind leg "
            << head_leg << ", front leg<->back " << leg_body << ", head<->tail " << head_tail
            << "; true partner has the smallest increment for " << top1 << "/" << n << " landmarks\n";
  // measured: true 1.65e-2, head<->hind leg 4.2e-2 (2.5x), front leg<->back 2.6e-2 (1.6x),
  // head<->tail 3.9e-2 (2.4x); top-1 20/21
  EXPECT_GT(head_leg, 1.8 * truth);
  EXPECT_GT(leg_body, 1.3 * truth);
  EXPECT_GT(head_tail, 1.8 * truth);
  EXPECT_GE(top1, 18);
}

TEST(IncrementalIcdTest, pushes_are_the_increments_and_truncation_restores_prefixes) {
  for (bool degenerate : {true, false}) {
    const RestPosedTables tables(degenerate);
    const IntersectionConfiguration& ia = tables.rest_table;
    const IntersectionConfiguration& ib = tables.posed_table;
    IncrementalIcd icd(ia, ib);
    EXPECT_EQ(icd.size(), 0u);
    EXPECT_EQ(icd.raw(), 0.0);
    // A search-like walk: grow, cut back, grow another way; every push must be the increment
    // of the current path, bit for bit, and raw() the ICD of the path.
    std::mt19937 rng(7);
    Matches path;
    for (int step = 0; step < 60; ++step) {
      if (path.size() >= 3 && rng() % 3 == 0) {
        const std::size_t keep = rng() % path.size();
        path.resize(keep);
        icd.truncate(keep);
      }
      const std::pair<int, int> next(static_cast<int>(rng() % kNumLabels), static_cast<int>(rng() % kNumLabels));
      const double expected = icd_increment(ia, ib, path, next);
      EXPECT_EQ(icd.push(next), expected) << "step " << step;
      path.push_back(next);
      ASSERT_EQ(icd.size(), path.size());
      const double full = intersection_configuration_distance(ia, ib, path);
      EXPECT_NEAR(icd.raw(), full, 1e-12 * std::max(1.0, full)) << "step " << step;
      EXPECT_NEAR(icd.raw(path.size() - 1), intersection_configuration_distance(ia, ib, Matches(path.begin(), path.end() - 1)),
                  1e-12 * std::max(1.0, full));
    }
    EXPECT_GT(icd.terms(), 0);
    icd.truncate(100);  // longer than the path: no effect
    EXPECT_EQ(icd.size(), path.size());
    icd.truncate(0);
    EXPECT_EQ(icd.raw(), 0.0);
    EXPECT_THROW(icd.push({kNumLabels, 0}), InvalidInputError);
    EXPECT_THROW(icd.push({0, -1}), InvalidInputError);
    EXPECT_EQ(icd.size(), 0u);  // a rejected push leaves the path as it was
  }
  ICOptions other;
  other.sigma_ratio *= 2.0;
  const IntersectionConfiguration ia(rest().mesh, rest().D), ib(posed().mesh, posed().D, other);
  EXPECT_THROW(IncrementalIcd(ia, ib), InvalidInputError);
}

}  // namespace
}  // namespace symcorr
