#pragma once
/// \file laplace_basis.h
/// \brief The low-frequency Laplace–Beltrami eigenbasis of a triangle mesh, the function space
/// in which `refine_map` (zoomout.h) represents a map between two surfaces.
/// \ingroup dense
///
/// The basis solves the generalised eigenproblem  L φ = λ M φ  for the `count` smallest λ, with L
/// the positive-semidefinite cotangent stiffness matrix and M the lumped (barycentric) vertex
/// areas. The eigenvectors are M-orthonormal: Φᵀ M Φ = I, so the coefficients of a function f in
/// the basis are Φᵀ M f. The mesh is first scaled to unit area, which makes the eigenvalues
/// independent of the mesh's size (and a basis of a rotated, moved or scaled copy equal up to the
/// sign of each eigenvector).
///
/// Spectra's shift-and-invert Lanczos solver (SymGEigsShiftSolver) finds the eigenpairs nearest a
/// small negative shift, so the factorised matrix L − σM is positive definite. Near-degenerate
/// faces get the heat method's treatment (their cotangents bounded by `max_cotangent`); faces with
/// a repeated vertex or zero area are skipped, and vertices of no face get a tiny mass so M stays
/// invertible (their basis values carry no meaning).
#include <Eigen/Core>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Options of `laplace_basis`.
struct LaplaceBasisOptions {
  int count = 120;               ///< number of eigenpairs; at least 1, fewer than the mesh's vertices
  double max_cotangent = 1e5;    ///< bound on |cot| of near-degenerate faces, as in the heat method
  int max_iterations = 1000;     ///< Lanczos restarts before SolverError
};

/// Eigenpairs of  L φ = λ M φ  on the unit-area copy of the mesh, λ ascending.
struct LaplaceBasis {
  Eigen::VectorXd eigenvalues;   ///< count, ascending (the first ≈ 0 per connected component)
  Eigen::MatrixXd eigenvectors;  ///< #V × count, M-orthonormal columns (Φᵀ M Φ = I)
  Eigen::VectorXd mass;          ///< #V lumped vertex areas of the unit-area copy (the M of Φᵀ M)
  int count() const { return static_cast<int>(eigenvalues.size()); }
};

/// \brief The `options.count` lowest Laplace–Beltrami eigenpairs of `mesh`.
/// \throw InvalidInputError for an empty mesh, non-finite coordinates, all faces degenerate or a
///        count out of range; SolverError when Spectra does not converge.
LaplaceBasis laplace_basis(const TriangleMesh& mesh, const LaplaceBasisOptions& options = {});

}  // namespace symcorr
