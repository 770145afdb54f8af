#pragma once
/// \file smacof.h
/// \brief Metric least-squares multidimensional scaling (MDS) by SMACOF.
/// \ingroup embedding
///
/// Given symmetric dissimilarities δ_ij (n×n), SMACOF ("Scaling by MAjorizing
/// a COmplicated Function", de Leeuw 1977) finds points x_1..x_n in R^k that
/// minimize the raw stress
///
///     σ(X) = Σ_{i<j} w_ij (‖x_i − x_j‖ − δ_ij)²
///
/// by repeated Guttman transforms X⁺ = V⁺ B(Z) Z (with unit weights
/// X⁺ = B(Z) Z / n). Each transform never increases σ.
///
/// The start configuration is classical (Torgerson) scaling: the top-k
/// eigenpairs of −½ J Δ⁽²⁾ J (J = I − 11ᵀ/n), X₀ = U_k Λ_k^{1/2} with negative
/// eigenvalues clamped to 0. For Euclidean dissimilarities this start is
/// already exact (up to a rigid motion).
///
/// **Determinism.** No random numbers are used (Spectra's Lanczos start
/// vector is a fixed-seed sequence); eigenvector signs are fixed so that the
/// component of largest magnitude (lowest index on ties) is positive. Equal
/// input gives bit-identical output.

#include <Eigen/Core>
#include <vector>

namespace symcorr {

/// How `smacof` builds its start configuration.
enum class SmacofInit {
  Classical,  ///< classical (Torgerson) scaling of the dissimilarities
  Given       ///< `SmacofOptions::initial_points` (n×dimensions)
};

/// Options of `smacof`.
struct SmacofOptions {
  int dimensions = 3;               ///< embedding dimension k (>= 1)
  int max_iterations = 100;         ///< cap on Guttman transforms (>= 0; 0 returns the start configuration)
  double relative_tolerance = 1e-6; ///< stop when (σ_prev − σ) / σ_prev falls below it (>= 0)
  SmacofInit init = SmacofInit::Classical;  ///< start configuration
  Eigen::MatrixXd initial_points;   ///< n×dimensions start points, read only when `init == SmacofInit::Given`
  bool record_history = false;      ///< fill `SmacofResult::stress_history`
  int dense_eigen_limit = 500;      ///< classical scaling uses Eigen's dense SelfAdjointEigenSolver up to this n,
                                    ///< Spectra's Lanczos SymEigsSolver beyond (falls back to dense if it fails)
};

/// Output of `smacof`.
struct SmacofResult {
  Eigen::MatrixXd points;             ///< n×dimensions configuration, centred at the origin
  double stress = 0.0;                ///< raw stress σ = Σ_{i<j} w_ij (d_ij − δ_ij)² of `points`
  double normalized_stress = 0.0;     ///< σ / Σ_{i<j} w_ij δ_ij² (0 when the denominator is 0)
  int iterations = 0;                 ///< Guttman transforms performed
  bool converged = false;             ///< stopped by the tolerance (or zero stress), not by the iteration cap
  std::vector<double> stress_history; ///< with `record_history`: σ of the start, then after each transform
};

/// \brief Metric least-squares MDS of a dissimilarity matrix by SMACOF.
///
/// @param dissimilarities n×n, symmetric (up to 1e-10 of its largest entry; it
///        is symmetrized by averaging), finite, non-negative, zero diagonal.
///        Zero off-diagonal entries (duplicates) are allowed.
/// @param opts            see `SmacofOptions`.
/// @param weights         optional n×n symmetric, finite, non-negative weights
///        w_ij (diagonal ignored); nullptr means all ones. With weights the
///        Moore–Penrose pseudo-inverse V⁺ of V (V_ij = −w_ij, V_ii = Σ_j w_ij)
///        is computed once (O(n³)).
/// @return points (n×dimensions), stress, iterations, convergence flag. n = 0
///         gives an empty 0×dimensions result; n = 1 a single point at the
///         origin; n = 2 the exact pair ±δ/2 on the first axis. When the
///         configuration has fewer than `dimensions` non-trivial axes, the
///         extra columns are 0.
///
/// The result is the configuration of lowest stress met: if roundoff makes a
/// transform raise σ (possible only once σ is at machine-precision level), the
/// previous configuration is kept and the run counts as converged.
///
/// \throw InvalidInputError for a non-square, non-symmetric, negative or
///        non-finite (∞/NaN) dissimilarity matrix — infinite distances mean a
///        disconnected input, whose parts the caller must embed separately —
///        a non-zero diagonal, invalid weights, `dimensions < 1`,
///        `max_iterations < 0`, a negative or NaN tolerance, or a `Given`
///        start of the wrong shape or with non-finite entries.
/// \throw SolverError if the dense eigen solver of the classical start fails.
///
/// The classical start ignores `weights` (it scales the full Δ). Cost: the
/// start is O(n³) with the dense solver (~25 ms at n = 300, ~100 ms at n = 500
/// on the development machine), each transform O(n²·k) (~0.25 ms at n = 300).
SmacofResult smacof(const Eigen::MatrixXd& dissimilarities, const SmacofOptions& opts = {},
                    const Eigen::MatrixXd* weights = nullptr);

/// \brief Classical (Torgerson) scaling alone: X₀ = U_k Λ_k^{1/2} of −½ J Δ⁽²⁾ J.
/// @param dissimilarities n×n, validated as in `smacof`.
/// @param dimensions      k >= 1.
/// @param dense_eigen_limit dense eigen solver up to this n, Spectra beyond.
/// @return n×k centred points (columns beyond the number of positive eigenvalues are 0).
/// \throw InvalidInputError as `smacof`.
Eigen::MatrixXd classical_scaling(const Eigen::MatrixXd& dissimilarities, int dimensions = 3,
                                  int dense_eigen_limit = 500);

/// \brief Raw stress Σ_{i<j} w_ij (‖x_i − x_j‖ − δ_ij)² of a configuration.
/// @param points          n×k configuration.
/// @param dissimilarities n×n (only the strict upper triangle is read).
/// @param weights         optional n×n weights (strict upper triangle read), nullptr = ones.
/// \throw InvalidInputError when the sizes disagree.
double smacof_stress(const Eigen::MatrixXd& points, const Eigen::MatrixXd& dissimilarities,
                     const Eigen::MatrixXd* weights = nullptr);

}  // namespace symcorr
