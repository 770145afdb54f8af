#pragma once
/// \file heat_method.h
/// \brief Geodesic distance on triangle soups by the heat method
/// (K. Crane, C. Weischedel, M. Wardetzky, "Geodesics in Heat", ACM TOG 2013).
/// \ingroup geodesics
///
/// The solver factors two sparse SPD systems once per mesh and then answers
/// single-source, multi-source and batched ("one column per source") distance
/// queries with back-substitutions only:
///
/// 1. heat:    (M + t·L) u = M·δ_S                (one implicit Euler step)
/// 2. field:   X = −∇u / |∇u|                     (per face)
/// 3. Poisson: L φ = Gᵀ·A·X                       (φ ≈ geodesic distance + const)
///
/// L is the positive-semidefinite cotan Laplacian, M the lumped barycentric
/// vertex areas (one third of each incident face area), G the per-face
/// gradient, A the face areas and t = `time_factor`·h² with h the mean edge
/// length over the whole mesh (one t for all components).
///
/// **Accuracy** (t = h², measured by the tests): about 0.3 % mean / 0.8 % max
/// error of π·r on an icosphere with 20 480 faces; against exact polyhedral
/// geodesics 0.5–1.3 % mean / 1.8–3.9 % max of the largest distance on SHREC'07
/// meshes. Near a source the cone tip is rounded (distances up to ~0.2 h short).
///
/// **Robustness.** The input is a triangle soup. Faces with a repeated index or
/// area ≤ `kDegenerateAreaTolerance`·diag² (diag = bounding-box diagonal) are
/// skipped. Near-degenerate faces are tamed by bounding the cotangents: the
/// face area used in the cotangent/gradient denominators is raised to at least
/// l_max²/(2·`max_cotangent`), which scales the face's three cotangents by the
/// same factor (so every |cot| ≤ `max_cotangent` and each face's stiffness
/// matrix stays positive semidefinite). Vertices that belong to no kept face
/// get distance +∞, and so do all vertices of a component (faces sharing a
/// vertex) that contains no source.
///
/// **Poisson gauge.** L is singular (constants per component). Instead of a
/// diagonal regularization the Poisson system pins one vertex per component
/// (the smallest vertex index of the component, φ = 0 there), which leaves an
/// exactly SPD system; the result is then shifted per component so that the
/// minimum over that component's sources is 0, and negative values are
/// clamped to 0.

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Boundary condition of the heat step on open meshes (no effect on closed ones).
///
/// Neumann makes the heat isolines meet the boundary at right angles, Dirichlet
/// makes the boundary itself an isoline; true distance isolines are in between,
/// hence the Average default. Dirichlet is poor where shortest paths run along
/// the boundary (the heat gradient is forced normal to it): with a source on or
/// near the boundary it over- or underestimates distances along the boundary by
/// several percent.
enum class HeatBoundary {
  Neumann,    ///< zero normal derivative (natural condition)
  Dirichlet,  ///< u = 0 on all boundary vertices. A component whose sources all lie on the boundary
              ///< would get no heat, so there the Neumann solution is used instead.
  Average     ///< mean of the Neumann and Dirichlet (u = 0 on all boundary vertices) heat solutions,
              ///< as recommended by Crane et al.; default. A source on the boundary adds no Dirichlet
              ///< heat, so a column whose sources all lie on the boundary is the Neumann solution.
};

/// Options of `HeatMethodSolver`.
struct HeatMethodOptions {
  double time_factor = 1.0;                      ///< m in t = m·h² (h = mean edge length); larger is smoother, must be > 0
  HeatBoundary boundary = HeatBoundary::Average; ///< heat-step boundary condition on open meshes
  double max_cotangent = 1e5;                    ///< bound on |cot| of near-degenerate faces (see file comment), must be > 0
  int num_threads = 1;                           ///< threads used by `distances()` to split its column blocks; 1 = serial (default: the solves are memory bound, ~15 % gain on 2 cores), 0 = hardware concurrency
};

/// \brief Heat-method geodesic distance solver on a `TriangleMesh`.
///
/// Construction assembles and factors (Eigen::SimplicialLDLT) the heat system
/// (always with Neumann conditions, once more restricted to the interior
/// vertices when the mesh has a boundary and the mode is Dirichlet or Average)
/// and the pinned Poisson system. All queries are
/// `const` and thread-safe. Distances are in mesh units and indexed like
/// `mesh.V` (file order).
class HeatMethodSolver {
 public:
  /// \brief Assemble and factor the operators of `mesh`.
  /// @param mesh  triangle soup (#V×3 positions, #F×3 indices); it is copied.
  /// @param opts  solver options.
  /// \throw InvalidInputError when a face index is out of range, a vertex used
  ///        by a face has a non-finite coordinate, every face is degenerate, or
  ///        an option is out of range.
  /// \throw SolverError when a factorization fails.
  explicit HeatMethodSolver(const TriangleMesh& mesh, const HeatMethodOptions& opts = {});

  /// \brief Geodesic distance from the nearest of several sources.
  /// @param sources  vertex indices (duplicates are allowed; must not be empty).
  /// @return #V distances, ≥ 0: in each component the smallest value over its
  ///         sources is exactly 0 (the other sources of that component come out
  ///         near 0, typically < h/4); +∞ in components without a source and at
  ///         unreferenced vertices. A source that is itself unreferenced gets 0
  ///         and influences nothing else.
  /// \throw InvalidInputError when `sources` is empty or an index is out of [0, #V).
  /// \throw SolverError when the solve produces non-finite values.
  Eigen::VectorXd distance(const std::vector<int>& sources) const;

  /// \brief Geodesic distance from one source vertex; same as `distance({source})`.
  /// \throw InvalidInputError when `source` is out of [0, #V).
  Eigen::VectorXd distance(int source) const;

  /// \brief Batched single-source distances (the hot path).
  /// @param sources  k vertex indices (may be empty).
  /// @return #V×k matrix; column j is `distance(sources[j])` (equal up to
  ///         rounding). Columns are solved in blocks of up to 32 right-hand
  ///         sides with one sweep of each factor per block, the blocks split
  ///         over `num_threads` threads.
  /// \throw InvalidInputError when an index is out of [0, #V).
  /// \throw SolverError when a solve produces non-finite values.
  Eigen::MatrixXd distances(const std::vector<int>& sources) const;

  /// \brief Per-face gradient of a piecewise-linear vertex function.
  /// @param scalar  #V values (only vertices of kept faces are read).
  /// @return #F×3 gradients (exact for the linear interpolant, true face areas;
  ///         zero rows on skipped faces).
  /// \throw InvalidInputError when `scalar` does not have #V entries.
  Eigen::MatrixX3d face_gradients(const Eigen::VectorXd& scalar) const;

  /// \brief Unit face normals following the face winding (right-hand rule:
  /// (p1−p0)×(p2−p0)); #F×3, zero rows on skipped faces.
  Eigen::MatrixX3d face_normals() const;

  /// Heat time step t = time_factor·h².
  double time_step() const { return t_; }
  /// Mean length h of the unique edges of the kept faces.
  double mean_edge_length() const { return h_; }
  /// True when some kept edge is used by exactly one kept face.
  bool has_boundary() const { return !boundary_compact_.empty(); }
  /// Number of faces skipped as degenerate.
  int n_skipped_faces() const { return n_skipped_; }
  /// Number of face components (faces sharing a vertex) among the kept faces.
  int n_components() const { return n_comp_; }
  /// #F: true for the faces used in the operators.
  const std::vector<bool>& kept_faces() const { return kept_; }
  /// #V: component of each vertex, −1 for vertices in no kept face.
  const std::vector<int>& vertex_components() const { return vertex_comp_; }
  /// The options in use.
  const HeatMethodOptions& options() const { return opts_; }
  /// Columns solved again with a larger time step so far. Far from a source the heat
  /// can fall below the factorization's rounding error; its normalized gradient is then
  /// noise and the Poisson step puts the source above much of the surface (seen from the
  /// thin tail tip of CGAL's cow.off: 96 % of the vertices came out at distance 0). A column
  /// where more than 0.5 % of the vertices (at least 8) lie more than one mean edge length
  /// below the source is solved again with 4× the time step, then 16× (a second solver built on
  /// first need; it factors its heat system and shares this solver's Poisson factor).
  int n_retried_columns() const;

 private:
  using SpMat = Eigen::SparseMatrix<double>;
  using LDLT = Eigen::SimplicialLDLT<SpMat>;
  /// The fallback solver: `mesh` and `opts` as the public constructor, reusing `poisson` (the
  /// Poisson factor depends on the mesh only, not on the time step).
  HeatMethodSolver(const TriangleMesh& mesh, const HeatMethodOptions& opts, std::shared_ptr<const LDLT> poisson);

  void check_source(int s) const;
  /// Solve one column per entry of `groups` (each entry a set of sources) into
  /// `out` (#V×groups.size()). Serial; indices already checked. `broken[j]` is set
  /// when column j failed (see `n_retried_columns`).
  void solve_block(const std::vector<std::vector<int>>& groups, Eigen::Ref<Eigen::MatrixXd> out,
                   std::vector<char>& broken) const;
  /// Re-solve the broken columns of `out` with a solver of 4× the time step.
  void retry_broken(const std::vector<std::vector<int>>& groups, const std::vector<char>& broken,
                    Eigen::Ref<Eigen::MatrixXd> out) const;
  struct Fallback;
  std::shared_ptr<Fallback> fallback_;  // the larger-step solver, built on first need
  int retries_left_ = 2;                // 4× and 16× the time step

  HeatMethodOptions opts_;
  RowMatrixX3d V_;
  RowMatrixX3i F_;
  int nv_ = 0;                       // #V of the input
  int n_act_ = 0;                    // vertices in kept faces
  int n_comp_ = 0;
  int n_skipped_ = 0;
  double h_ = 0.0, t_ = 0.0;
  std::vector<bool> kept_;           // #F
  std::vector<int> vertex_comp_;     // #V, -1 inactive
  std::vector<int> compact_;         // #V -> compact id or -1
  std::vector<int> active_;          // compact -> mesh vertex
  std::vector<int> comp_of_compact_; // compact -> component

  // Kept faces: compact corner ids, gradient basis vectors (N×e_k / 2A') and weight A'.
  std::vector<Eigen::Vector3i> kf_;
  std::vector<Eigen::Matrix3d> kgrad_;  // columns = gradient of the hat function of corner k
  std::vector<double> kweight_;

  Eigen::VectorXd mass_;             // compact lumped areas
  LDLT heat_neumann_;                // M + tL, always factored
  bool use_dirichlet_ = false;       // boundary present and mode Dirichlet or Average
  std::vector<int> boundary_compact_;   // compact ids of boundary vertices
  std::vector<int> interior_of_compact_; // compact -> interior index or -1 (boundary)
  std::vector<int> interior_;            // interior index -> compact
  LDLT heat_dirichlet_;
  std::vector<int> poisson_of_compact_;  // compact -> poisson index or -1 (pinned)
  std::vector<int> poisson_;             // poisson index -> compact
  std::shared_ptr<const LDLT> poisson_ldlt_;  // shared with the fallback solver (same mesh, same L)
};

}  // namespace symcorr
