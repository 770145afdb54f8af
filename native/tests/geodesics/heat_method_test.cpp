// Tests of the heat-method geodesic solver (symcorr/geodesics/heat_method.h).
//
// Accuracy bounds were set from measured errors (shown in the comments) with a
// modest margin, so a regression in the discretization makes them fail.

#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include "helpers.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/topology.h"
#include "symcorr/geodesics/heat_method.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/shapes/primitives.h"

namespace symcorr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Fixtures
// ---------------------------------------------------------------------------

/// Flat (n+1)×(n+1) grid of size×size in the z = 0 plane, alternating diagonals.
TriangleMesh make_grid(int n, double size) {
  TriangleMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.row(j * (n + 1) + i) << size * i / n, size * j / n, 0.0;
  m.F.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      if ((i + j) % 2 == 0) {
        m.F.row(f++) << a, b, d;
        m.F.row(f++) << a, d, c;
      } else {
        m.F.row(f++) << a, b, c;
        m.F.row(f++) << b, d, c;
      }
    }
  return m;
}

/// Mesh `a` followed by mesh `b` (indices of `b` shifted), `b` translated by `offset`.
TriangleMesh concat(const TriangleMesh& a, const TriangleMesh& b, const Eigen::RowVector3d& offset) {
  TriangleMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V.topRows(a.V.rows()) = a.V;
  m.V.bottomRows(b.V.rows()) = b.V.rowwise() + offset;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F.topRows(a.F.rows()) = a.F;
  m.F.bottomRows(b.F.rows()) = b.F.array() + static_cast<int>(a.V.rows());
  return m;
}

/// Keep only the faces whose centroid has z <= zmax (opens the sphere at the top).
TriangleMesh remove_cap(const TriangleMesh& in, double zmax) {
  std::vector<int> keep;
  for (int f = 0; f < in.n_faces(); ++f) {
    const double z = (in.V(in.F(f, 0), 2) + in.V(in.F(f, 1), 2) + in.V(in.F(f, 2), 2)) / 3.0;
    if (z <= zmax) keep.push_back(f);
  }
  TriangleMesh m;
  m.V = in.V;  // vertices of the cap stay as unreferenced vertices
  m.F.resize(static_cast<int>(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) m.F.row(static_cast<int>(i)) = in.F.row(keep[i]);
  return m;
}

/// Icosphere with every vertex pushed radially by a smooth bump (non-uniform curvature).
TriangleMesh make_bumpy_sphere(int subdivisions) {
  TriangleMesh m = make_icosphere(subdivisions);
  for (int v = 0; v < m.n_vertices(); ++v) {
    const Eigen::RowVector3d p = m.V.row(v);
    const double r = 1.0 + 0.15 * std::sin(3.0 * p.x()) * std::cos(2.0 * p.y()) + 0.1 * p.z() * p.z();
    m.V.row(v) = r * p;
  }
  return m;
}

/// Exact shortest paths along mesh edges (an upper bound of the geodesic distance).
Eigen::VectorXd edge_dijkstra(const TriangleMesh& m, int source) {
  const auto adj = vertex_adjacency(m);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(m.n_vertices(), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  d[source] = 0.0;
  pq.push({0.0, source});
  while (!pq.empty()) {
    const auto [du, u] = pq.top();
    pq.pop();
    if (du > d[u]) continue;
    for (int v : adj[u]) {
      const double nd = du + (m.V.row(u) - m.V.row(v)).norm();
      if (nd < d[v]) {
        d[v] = nd;
        pq.push({nd, v});
      }
    }
  }
  return d;
}

/// Great-circle distance on a sphere of radius r centred at the origin.
double great_circle(const Eigen::RowVector3d& p, const Eigen::RowVector3d& q, double r) {
  return r * std::acos(std::clamp(p.dot(q) / (r * r), -1.0, 1.0));
}

struct ErrorStats {
  double mean = 0.0, max = 0.0;
};

/// Absolute error of `d` against `ref` over the vertices where `ref` is finite.
ErrorStats abs_error(const Eigen::VectorXd& d, const Eigen::VectorXd& ref) {
  ErrorStats s;
  int n = 0;
  for (int i = 0; i < d.size(); ++i) {
    if (!std::isfinite(ref[i])) continue;
    const double e = std::abs(d[i] - ref[i]);
    s.mean += e;
    s.max = std::max(s.max, e);
    ++n;
  }
  if (n > 0) s.mean /= n;
  return s;
}

int nearest_vertex(const TriangleMesh& m, const Eigen::RowVector3d& p) {
  int best = 0;
  (m.V.rowwise() - p).rowwise().squaredNorm().minCoeff(&best);
  return best;
}

// ---------------------------------------------------------------------------
// Accuracy
// ---------------------------------------------------------------------------

TEST(HeatMethodTest, sphere_matches_great_circle_distance) {
  for (double r : {1.0, 3.0}) {
    const TriangleMesh m = make_icosphere(5, r);
    const HeatMethodSolver solver(m);
    const std::vector<int> sources = {0, 1234, 5000, 9001};
    const Eigen::MatrixXd D = solver.distances(sources);
    for (size_t j = 0; j < sources.size(); ++j) {
      Eigen::VectorXd ref(m.n_vertices());
      for (int v = 0; v < m.n_vertices(); ++v) ref[v] = great_circle(m.V.row(sources[j]), m.V.row(v), r);
      const ErrorStats e = abs_error(D.col(static_cast<int>(j)), ref);
      const double scale = M_PI * r;
      std::cout << "[ sphere r=" << r << " src=" << sources[j] << " ] mean abs err / (pi r) = "
                << e.mean / scale << ", max / (pi r) = " << e.max / scale << "\n";
      // Measured (s = 5): mean 0.27–0.37 %, max 0.60–0.83 % of π·r, for both radii.
      EXPECT_LT(e.mean / scale, 0.005) << "r=" << r << " source " << sources[j];
      EXPECT_LT(e.max / scale, 0.012) << "r=" << r << " source " << sources[j];
      EXPECT_EQ(D(sources[j], static_cast<int>(j)), 0.0);
    }
  }
}

TEST(HeatMethodTest, sphere_distance_is_symmetric) {
  const TriangleMesh m = make_icosphere(5);
  const HeatMethodSolver solver(m);
  std::vector<int> s;
  for (int i = 0; i < 12; ++i) s.push_back((i * 821) % m.n_vertices());
  const Eigen::MatrixXd D = solver.distances(s);
  double max_asym = 0.0;
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = 0; j < s.size(); ++j)
      max_asym = std::max(max_asym, std::abs(D(s[i], static_cast<int>(j)) - D(s[j], static_cast<int>(i))));
  std::cout << "[ symmetry ] max |d(a,b) - d(b,a)| / pi = " << max_asym / M_PI << "\n";
  EXPECT_LT(max_asym / M_PI, 0.005);  // measured 0.29 %
}

TEST(HeatMethodTest, bounded_by_edge_paths_and_euclidean_distance) {
  struct Case {
    const char* name;
    TriangleMesh mesh;
    double rel_tol, abs_tol;  // slack: rel_tol·bound + abs_tol·h
  };
  std::vector<Case> cases;
  cases.push_back({"icosphere4", make_icosphere(4), 0.01, 0.25});
  cases.push_back({"bumpy_sphere4", make_bumpy_sphere(4), 0.01, 0.25});
  cases.push_back({"open_sphere4", remove_cap(make_icosphere(4), 0.6), 0.01, 0.25});
  // The square's boundary bends the isolines (up to ~0.9 h too short near the
  // boundary, measured with the Average default), so it gets more slack.
  cases.push_back({"grid40", make_grid(40, 2.0), 0.02, 0.6});
  for (const Case& c : cases) {
    const HeatMethodSolver solver(c.mesh);
    const double h = solver.mean_edge_length();
    std::vector<int> sources;
    for (int v = 0; v < c.mesh.n_vertices() && sources.size() < 3; v += c.mesh.n_vertices() / 3 + 7)
      if (solver.vertex_components()[v] >= 0) sources.push_back(v);
    const Eigen::MatrixXd D = solver.distances(sources);
    // Bounds with a relative and an absolute slack (the heat method rounds the
    // distance cone at the source and bends isolines near a boundary, O(h)
    // absolute effects). "Use" = largest violation ratio; the test needs < 1.
    double use_upper = 0.0, use_lower = 0.0;
    for (size_t j = 0; j < sources.size(); ++j) {
      const Eigen::VectorXd de = edge_dijkstra(c.mesh, sources[j]);
      for (int v = 0; v < c.mesh.n_vertices(); ++v) {
        if (solver.vertex_components()[v] < 0) {
          EXPECT_EQ(D(v, static_cast<int>(j)), kInf);
          continue;
        }
        const double d = D(v, static_cast<int>(j));
        ASSERT_TRUE(std::isfinite(d)) << c.name << " vertex " << v;
        const double eu = (c.mesh.V.row(v) - c.mesh.V.row(sources[j])).norm();
        use_upper = std::max(use_upper, (d - de[v]) / (c.rel_tol * de[v] + c.abs_tol * h));
        use_lower = std::max(use_lower, (eu - d) / (c.rel_tol * eu + c.abs_tol * h));
      }
    }
    std::cout << "[ bounds " << c.name << " ] heat <= edge*(1+" << c.rel_tol << ")+" << c.abs_tol
              << "h: use " << use_upper << "; heat >= euclid*(1-" << c.rel_tol << ")-" << c.abs_tol
              << "h: use " << use_lower << "\n";
    EXPECT_LT(use_upper, 1.0) << c.name;
    EXPECT_LT(use_lower, 1.0) << c.name;
  }
}

TEST(HeatMethodTest, flat_grid_matches_euclidean_distance) {
  // On a flat disk-like patch geodesics are straight lines.
  const TriangleMesh m = make_grid(60, 2.0);
  for (HeatBoundary b : {HeatBoundary::Neumann, HeatBoundary::Dirichlet, HeatBoundary::Average}) {
    HeatMethodOptions o;
    o.boundary = b;
    const HeatMethodSolver solver(m, o);
    const int src = nearest_vertex(m, Eigen::RowVector3d(1.0, 1.0, 0.0));
    const Eigen::VectorXd d = solver.distance(src);
    Eigen::VectorXd ref(m.n_vertices());
    for (int v = 0; v < m.n_vertices(); ++v) ref[v] = (m.V.row(v) - m.V.row(src)).norm();
    const ErrorStats e = abs_error(d, ref);
    std::cout << "[ grid boundary=" << static_cast<int>(b) << " ] mean abs err / diam = " << e.mean / 2.0
              << ", max / diam = " << e.max / 2.0 << "\n";
    // Measured mean / max: Neumann 0.43 / 1.7 %, Dirichlet 0.42 / 4.1 %, Average 0.30 / 0.91 %.
    const double max_bound = b == HeatBoundary::Neumann ? 0.025 : (b == HeatBoundary::Dirichlet ? 0.055 : 0.015);
    EXPECT_LT(e.mean / 2.0, 0.006);
    EXPECT_LT(e.max / 2.0, max_bound);
  }
}

// ---------------------------------------------------------------------------
// Sources and components
// ---------------------------------------------------------------------------

TEST(HeatMethodTest, multi_source_is_min_of_single_sources) {
  const TriangleMesh m = make_icosphere(5);
  const HeatMethodSolver solver(m);
  const std::vector<int> s = {nearest_vertex(m, Eigen::RowVector3d(0, 0, 1)),
                              nearest_vertex(m, Eigen::RowVector3d(1, 0, 0)),
                              nearest_vertex(m, Eigen::RowVector3d(0, -0.6, -0.8))};
  const Eigen::VectorXd multi = solver.distance(s);
  const Eigen::MatrixXd single = solver.distances(s);
  const Eigen::VectorXd mn = single.rowwise().minCoeff();
  const ErrorStats e = abs_error(multi, mn);
  std::cout << "[ multi-source ] mean |multi - min single| / pi = " << e.mean / M_PI
            << ", max / pi = " << e.max / M_PI << "\n";
  // Measured: mean 0.37 %, max 1.8 % (at the cut between the sources' regions).
  EXPECT_LT(e.mean / M_PI, 0.006);
  EXPECT_LT(e.max / M_PI, 0.025);
  // Only the smallest source value of a component is shifted to exactly 0.
  EXPECT_EQ(std::min({multi[s[0]], multi[s[1]], multi[s[2]]}), 0.0);
  // The other sources are not exactly 0 (measured up to 0.23 h).
  for (int v : s) EXPECT_LT(multi[v], 0.5 * solver.mean_edge_length()) << "source " << v << ": " << multi[v];
}

TEST(HeatMethodTest, distances_columns_equal_single_source_calls) {
  const TriangleMesh m = make_icosphere(4);
  for (int threads : {1, 3}) {
    HeatMethodOptions o;
    o.num_threads = threads;
    const HeatMethodSolver solver(m, o);
    std::vector<int> s;
    for (int i = 0; i < 40; ++i) s.push_back((i * 97) % m.n_vertices());  // > one block of 32 columns
    const Eigen::MatrixXd D = solver.distances(s);
    ASSERT_EQ(D.rows(), m.n_vertices());
    ASSERT_EQ(D.cols(), 40);
    for (size_t j = 0; j < s.size(); j += 7)
      EXPECT_LT((D.col(static_cast<int>(j)) - solver.distance(s[j])).cwiseAbs().maxCoeff(), 1e-9);
  }
  const HeatMethodSolver solver(m);
  EXPECT_EQ(solver.distances({}).cols(), 0);
}

TEST(HeatMethodTest, unreachable_component_is_infinite) {
  // Same mesh twice (the time step uses the mean edge length of the whole mesh).
  const TriangleMesh a = make_icosphere(3), b = make_icosphere(3);
  const TriangleMesh m = concat(a, b, Eigen::RowVector3d(5, 0, 0));
  const HeatMethodSolver solver(m);
  EXPECT_EQ(solver.n_components(), 2);
  const Eigen::VectorXd d = solver.distance(7);
  for (int v = 0; v < a.n_vertices(); ++v) EXPECT_TRUE(std::isfinite(d[v])) << v;
  for (int v = a.n_vertices(); v < m.n_vertices(); ++v) EXPECT_EQ(d[v], kInf) << v;

  // The result on the first sphere is not affected by the other component.
  const Eigen::VectorXd alone = HeatMethodSolver(a).distance(7);
  EXPECT_LT((d.head(a.n_vertices()) - alone).cwiseAbs().maxCoeff(), 1e-9);

  // One source per component: both finite, each shifted to 0 at its source.
  const int src_b = a.n_vertices() + 3;
  const Eigen::VectorXd d2 = solver.distance(std::vector<int>{7, src_b});
  EXPECT_TRUE(d2.allFinite());
  EXPECT_EQ(d2[7], 0.0);
  EXPECT_EQ(d2[src_b], 0.0);
  // Components are independent: each part equals its own single-source solve.
  EXPECT_LT((d2.head(a.n_vertices()) - alone).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((d2.tail(b.n_vertices()) - HeatMethodSolver(b).distance(3)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(HeatMethodTest, invalid_input_throws) {
  const TriangleMesh m = make_icosphere(2);
  const HeatMethodSolver solver(m);
  EXPECT_THROW(solver.distance(-1), InvalidInputError);
  EXPECT_THROW(solver.distance(m.n_vertices()), InvalidInputError);
  EXPECT_THROW(solver.distance(std::vector<int>{}), InvalidInputError);
  EXPECT_THROW(solver.distances({0, 5, m.n_vertices() + 10}), InvalidInputError);
  EXPECT_THROW(solver.face_gradients(Eigen::VectorXd::Zero(3)), InvalidInputError);

  TriangleMesh bad = m;
  bad.F(4, 1) = m.n_vertices();
  EXPECT_THROW(HeatMethodSolver{bad}, InvalidInputError);
  bad = m;
  bad.V(bad.F(0, 0), 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(HeatMethodSolver{bad}, InvalidInputError);
  TriangleMesh flat;
  flat.V.resize(3, 3);
  flat.V << 0, 0, 0, 1, 0, 0, 2, 0, 0;  // collinear: only a degenerate face
  flat.F.resize(1, 3);
  flat.F << 0, 1, 2;
  EXPECT_THROW(HeatMethodSolver{flat}, InvalidInputError);
  HeatMethodOptions o;
  o.time_factor = 0.0;
  EXPECT_THROW(HeatMethodSolver(m, o), InvalidInputError);
}

TEST(HeatMethodTest, degenerate_faces_and_unreferenced_vertex) {
  const TriangleMesh base = make_icosphere(4);
  TriangleMesh m;
  const int nv = base.n_vertices();
  // Extra vertices: nv   = unreferenced,
  //                 nv+1..nv+3 = collinear triple (only in a zero-area face),
  //                 nv+4 = a point almost on the edge (F(0,0), F(0,1)): a sliver face.
  m.V.resize(nv + 5, 3);
  m.V.topRows(nv) = base.V;
  m.V.row(nv) << 10, 10, 10;
  m.V.row(nv + 1) << 3, 0, 0;
  m.V.row(nv + 2) << 3.5, 0, 0;
  m.V.row(nv + 3) << 4, 0, 0;
  const int a = base.F(0, 0), b = base.F(0, 1);
  const Eigen::RowVector3d mid = 0.5 * (base.V.row(a) + base.V.row(b));
  m.V.row(nv + 4) = mid * (1.0 + 1e-7);  // sliver: height ~1e-7 on an edge of length ~0.08
  m.F.resize(base.n_faces() + 4, 3);
  m.F.topRows(base.n_faces()) = base.F;
  const int nf = base.n_faces();
  m.F.row(nf) << 5, 5, 9;                   // repeated index
  m.F.row(nf + 1) << nv + 1, nv + 2, nv + 3; // zero area
  m.F.row(nf + 2) << a, nv + 4, b;          // near-degenerate sliver (kept, cotangent bounded)
  m.F.row(nf + 3) << 2, 2, 2;               // fully collapsed

  const HeatMethodSolver solver(m);
  EXPECT_EQ(solver.n_skipped_faces(), 3);
  const int src = base.F(100, 0);
  const Eigen::VectorXd d = solver.distance(src);
  for (int v = 0; v < nv; ++v) ASSERT_TRUE(std::isfinite(d[v])) << v;
  EXPECT_TRUE(std::isfinite(d[nv + 4]));
  for (int v = nv; v < nv + 4; ++v) EXPECT_EQ(d[v], kInf) << v;
  EXPECT_FALSE(d.array().isNaN().any());

  // The bad faces barely change the distances on the sphere. With Neumann the
  // sliver is a negligible fin; Average/Dirichlet also see its boundary edges
  // (u = 0 at the two sphere vertices it hangs on), a visible but local effect.
  const Eigen::VectorXd clean = HeatMethodSolver(base).distance(src);
  const double diff = (d.head(nv) - clean).cwiseAbs().maxCoeff();
  HeatMethodOptions neumann;
  neumann.boundary = HeatBoundary::Neumann;
  const Eigen::VectorXd dn = HeatMethodSolver(m, neumann).distance(src);
  const double diff_n = (dn.head(nv) - clean).cwiseAbs().maxCoeff();
  std::cout << "[ degenerate ] max change vs clean sphere / pi: Average " << diff / M_PI << ", Neumann "
            << diff_n / M_PI << "\n";
  EXPECT_LT(diff / M_PI, 0.02);    // measured 1.1 %
  EXPECT_LT(diff_n / M_PI, 1e-4);  // measured 1.1e-6

  // An unreferenced source is at distance 0 from itself only.
  const Eigen::VectorXd du = solver.distance(nv);
  EXPECT_EQ(du[nv], 0.0);
  EXPECT_EQ(du[0], kInf);
  EXPECT_FALSE(du.array().isNaN().any());

  // Face gradients/normals are zero on skipped faces and finite everywhere.
  const Eigen::MatrixX3d G = solver.face_gradients(d.unaryExpr([](double x) { return std::isfinite(x) ? x : 0.0; }));
  EXPECT_TRUE(G.allFinite());
  EXPECT_EQ(G.row(nf).norm(), 0.0);
  EXPECT_EQ(solver.face_normals().row(nf + 1).norm(), 0.0);
}

// ---------------------------------------------------------------------------
// Boundary conditions
// ---------------------------------------------------------------------------

TEST(HeatMethodTest, open_mesh_all_boundary_modes) {
  // Sphere with the cap z > 0.7 removed. From the south pole the geodesics are
  // meridians, which avoid the hole, so the great-circle distance stays exact.
  const TriangleMesh m = remove_cap(make_icosphere(5), 0.7);
  const int south = nearest_vertex(m, Eigen::RowVector3d(0, 0, -1));
  Eigen::VectorXd ref(m.n_vertices());
  for (int v = 0; v < m.n_vertices(); ++v) ref[v] = great_circle(m.V.row(south), m.V.row(v), 1.0);

  // Sources on and near the boundary circle (z = 0.7): check the edge-path and
  // Euclidean bounds. Shortest paths from there to other boundary points hug
  // the boundary, where Dirichlet forces the heat gradient normal to it, so
  // pure Dirichlet errs most; a source exactly on the boundary gets no
  // Dirichlet heat and uses the Neumann solution in every mode.
  std::vector<int> boundary_vertices;
  for (const EdgeUse& e : edge_uses(m))
    if (e.faces == 1) boundary_vertices.push_back(e.a);
  ASSERT_FALSE(boundary_vertices.empty());
  const std::vector<int> near_sources = {boundary_vertices[boundary_vertices.size() / 2],
                                         nearest_vertex(m, Eigen::RowVector3d(0.8, 0.0, 0.6))};
  std::vector<Eigen::VectorXd> de;
  for (int s : near_sources) de.push_back(edge_dijkstra(m, s));

  for (HeatBoundary b : {HeatBoundary::Neumann, HeatBoundary::Dirichlet, HeatBoundary::Average}) {
    HeatMethodOptions o;
    o.boundary = b;
    const HeatMethodSolver solver(m, o);
    EXPECT_TRUE(solver.has_boundary());
    const double h = solver.mean_edge_length();
    const Eigen::VectorXd d = solver.distance(south);
    for (int v = 0; v < m.n_vertices(); ++v) {
      if (solver.vertex_components()[v] < 0)
        EXPECT_EQ(d[v], kInf);
      else
        ASSERT_TRUE(std::isfinite(d[v]));
    }
    Eigen::VectorXd ref_used = ref;
    for (int v = 0; v < m.n_vertices(); ++v)
      if (solver.vertex_components()[v] < 0) ref_used[v] = kInf;
    const ErrorStats e = abs_error(d, ref_used);
    std::cout << "[ open sphere boundary=" << static_cast<int>(b) << " ] south pole: mean abs err / pi = "
              << e.mean / M_PI << ", max / pi = " << e.max / M_PI;
    // Measured mean / max: Neumann 0.32 / 0.77 %, Dirichlet 0.32 / 1.36 %, Average 0.32 / 0.94 %.
    EXPECT_LT(e.mean / M_PI, 0.005);
    EXPECT_LT(e.max / M_PI, b == HeatBoundary::Dirichlet ? 0.02 : 0.012);

    // Measured use with these slacks, near-boundary source (upper / lower):
    // Neumann(4 %) 0.03 / 0.7, Dirichlet(10 %) 0.53 / 0.60, Average(2 %) 0 / 0.29.
    const double rel_tol = b == HeatBoundary::Dirichlet ? 0.1 : (b == HeatBoundary::Neumann ? 0.04 : 0.02);
    const double abs_tol = 0.5;
    const Eigen::MatrixXd D = solver.distances(near_sources);
    for (size_t j = 0; j < near_sources.size(); ++j) {
      const int src = near_sources[j];
      EXPECT_EQ(D(src, static_cast<int>(j)), 0.0);
      double use_upper = 0.0, use_lower = 0.0;
      for (int v = 0; v < m.n_vertices(); ++v) {
        if (!std::isfinite(de[j][v])) continue;
        const double dv = D(v, static_cast<int>(j));
        ASSERT_TRUE(std::isfinite(dv));
        const double eu = (m.V.row(v) - m.V.row(src)).norm();
        use_upper = std::max(use_upper, (dv - de[j][v]) / (rel_tol * de[j][v] + abs_tol * h));
        use_lower = std::max(use_lower, (eu - dv) / (rel_tol * eu + abs_tol * h));
      }
      std::cout << "; source " << (j == 0 ? "on" : "near") << " boundary, bounds with (" << rel_tol << ", "
                << abs_tol << "h): use " << use_upper << " / " << use_lower;
      EXPECT_LT(use_upper, 1.0) << "source " << src;
      EXPECT_LT(use_lower, 1.0) << "source " << src;
    }
    std::cout << "\n";
  }
}

TEST(HeatMethodTest, closed_mesh_ignores_boundary_mode) {
  const TriangleMesh m = make_icosphere(3);
  HeatMethodOptions on, od;
  on.boundary = HeatBoundary::Neumann;
  od.boundary = HeatBoundary::Dirichlet;
  const HeatMethodSolver a(m), n(m, on), d(m, od);
  EXPECT_FALSE(a.has_boundary());
  const Eigen::VectorXd da = a.distance(11);
  EXPECT_LT((da - n.distance(11)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((da - d.distance(11)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(HeatMethodTest, time_factor_scales_time_step) {
  const TriangleMesh m = make_icosphere(3, 2.0);
  HeatMethodOptions o;
  o.time_factor = 4.0;
  const HeatMethodSolver s1(m), s4(m, o);
  EXPECT_NEAR(s1.time_step(), s1.mean_edge_length() * s1.mean_edge_length(), 1e-15);
  EXPECT_NEAR(s4.time_step(), 4.0 * s1.time_step(), 1e-15);
  // Smoother but still a geodesic distance.
  const Eigen::VectorXd d1 = s1.distance(0), d4 = s4.distance(0);
  EXPECT_LT((d1 - d4).cwiseAbs().maxCoeff(), 0.1 * 2.0 * M_PI);
}

// ---------------------------------------------------------------------------
// Face gradients and normals
// ---------------------------------------------------------------------------

TEST(HeatMethodTest, face_gradient_of_linear_function_is_exact) {
  const Eigen::Vector3d a(0.3, -1.2, 0.7);
  for (const TriangleMesh& m : {make_grid(10, 1.5), make_icosphere(3, 2.0)}) {
    const HeatMethodSolver solver(m);
    const Eigen::VectorXd f = m.V * a;
    const Eigen::MatrixX3d G = solver.face_gradients(f);
    const Eigen::MatrixX3d N = solver.face_normals();
    double worst = 0.0;
    for (int i = 0; i < m.n_faces(); ++i) {
      const Eigen::Vector3d n = N.row(i).transpose();
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      const Eigen::Vector3d tangential = a - a.dot(n) * n;
      worst = std::max(worst, (G.row(i).transpose() - tangential).norm());
    }
    EXPECT_LT(worst / a.norm(), 1e-10);
  }
}

TEST(HeatMethodTest, face_normals_follow_winding) {
  const TriangleMesh m = make_icosphere(3);
  const HeatMethodSolver solver(m);
  const Eigen::MatrixX3d N = solver.face_normals();
  for (int f = 0; f < m.n_faces(); ++f) {
    const Eigen::RowVector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0;
    EXPECT_GT(N.row(f).dot(c.normalized()), 0.99) << f;  // outward for the CCW icosphere
  }
  TriangleMesh flipped = m;
  flipped.F.col(1).swap(flipped.F.col(2));
  const Eigen::MatrixX3d Nf = HeatMethodSolver(flipped).face_normals();
  EXPECT_LT((N + Nf).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(HeatMethodTest, distance_gradient_has_unit_norm) {
  // |∇φ| ≈ 1 away from the source and its antipode.
  const TriangleMesh m = make_icosphere(5);
  const HeatMethodSolver solver(m);
  const Eigen::VectorXd d = solver.distance(0);
  const Eigen::MatrixX3d G = solver.face_gradients(d);
  double sum = 0.0;
  int n = 0;
  for (int f = 0; f < m.n_faces(); ++f) {
    const double df = d[m.F(f, 0)];
    if (df < 0.3 || df > M_PI - 0.3) continue;
    sum += std::abs(G.row(f).norm() - 1.0);
    ++n;
  }
  std::cout << "[ gradient ] mean | |grad d| - 1 | = " << sum / n << "\n";
  EXPECT_LT(sum / n, 0.01);  // measured 0.36 %
}

// ---------------------------------------------------------------------------
// Real data: exact polyhedral geodesics (CGAL Surface_mesh_shortest_path)
// ---------------------------------------------------------------------------

/// Exact geodesic distance from `source` to every vertex (Chen–Han / MMP style, CGAL).
Eigen::VectorXd exact_geodesics(const TriangleMesh& m, int source) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  using SP = CGAL::Surface_mesh_shortest_path<CGAL::Surface_mesh_shortest_path_traits<K, SM>>;
  SM sm;
  std::vector<SM::Vertex_index> vi;
  for (int i = 0; i < m.n_vertices(); ++i) vi.push_back(sm.add_vertex(K::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2))));
  for (int f = 0; f < m.n_faces(); ++f)
    if (sm.add_face(vi[m.F(f, 0)], vi[m.F(f, 1)], vi[m.F(f, 2)]) == SM::null_face()) return {};
  SP sp(sm);
  sp.add_source_point(vi[source]);
  sp.build_sequence_tree();
  Eigen::VectorXd d(m.n_vertices());
  for (int i = 0; i < m.n_vertices(); ++i) d[i] = sp.shortest_distance_to_source_points(vi[i]).first;
  return d;
}

TEST(HeatMethodTest, real_meshes_match_exact_geodesics) {
  if (!test::has_data()) GTEST_SKIP() << "benchmark data not found at " << test::data_dir();
  struct Case {
    const char* mesh;
    int source;
    double mean_bound, max_bound, rel_bound;  // errors relative to the largest exact distance; mean relative error
  };
  // Measured: 4.off (human) mean 0.48 %, max 1.75 %, mean rel 0.81 %;
  //           384.off (four-legged) mean 1.25 %, max 3.9 %, mean rel 2.5 %.
  for (const Case& c : {Case{"shrec07/4.off", 1837, 0.008, 0.03, 0.015}, Case{"shrec07/384.off", 1837, 0.02, 0.06, 0.04}}) {
    const TriangleMesh m = read_mesh(test::data_dir() + "/" + c.mesh);
    const Eigen::VectorXd ex = exact_geodesics(m, c.source);
    if (ex.size() == 0) GTEST_SKIP() << c.mesh << " is not a manifold surface for CGAL";
    const Eigen::VectorXd d = HeatMethodSolver(m).distance(c.source);
    const double dmax = ex.maxCoeff();
    double mean = 0.0, mx = 0.0, rel = 0.0;
    int nrel = 0;
    for (int v = 0; v < m.n_vertices(); ++v) {
      const double e = std::abs(d[v] - ex[v]);
      mean += e;
      mx = std::max(mx, e);
      if (ex[v] > 0.1 * dmax) {
        rel += e / ex[v];
        ++nrel;
      }
    }
    mean /= m.n_vertices();
    rel /= std::max(nrel, 1);
    std::cout << "[ exact " << c.mesh << " ] mean abs err / max dist = " << mean / dmax
              << ", max / max dist = " << mx / dmax << ", mean rel err (beyond 10 % of max) = " << rel << "\n";
    EXPECT_LT(mean / dmax, c.mean_bound) << c.mesh;
    EXPECT_LT(mx / dmax, c.max_bound) << c.mesh;
    EXPECT_LT(rel, c.rel_bound) << c.mesh;
  }
}

}  // namespace
}  // namespace symcorr
