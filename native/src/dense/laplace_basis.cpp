#include "symcorr/dense/laplace_basis.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/validate_mesh.h"

namespace symcorr {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

/// y = (A − σI)⁻¹ x for A = M^-1/2 L M^-1/2, through one sparse Cholesky factor of L − σM:
/// (A − σI)⁻¹ = M^1/2 (L − σM)⁻¹ M^1/2. Spectra's user-supplied shift-solve interface.
class ScaledShiftSolve {
 public:
  using Scalar = double;
  ScaledShiftSolve(const SpMat& L, const Eigen::VectorXd& mass) : L_(L), sqrt_mass_(mass.cwiseSqrt()), mass_(mass) {}
  Eigen::Index rows() const { return L_.rows(); }
  Eigen::Index cols() const { return L_.cols(); }
  void set_shift(double sigma) {
    SpMat shifted = L_;
    for (Eigen::Index i = 0; i < shifted.rows(); ++i) shifted.coeffRef(i, i) -= sigma * mass_[i];
    factor_.compute(shifted);
    if (factor_.info() != Eigen::Success)
      throw SolverError("Laplace basis: the shifted Laplacian could not be factorised");
  }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    y = sqrt_mass_.cwiseProduct(factor_.solve(sqrt_mass_.cwiseProduct(x)));
  }

 private:
  const SpMat& L_;
  Eigen::VectorXd sqrt_mass_, mass_;
  Eigen::SimplicialLDLT<SpMat> factor_;
};

}  // namespace

LaplaceBasis laplace_basis(const TriangleMesh& mesh, const LaplaceBasisOptions& options) {
  const int nv = mesh.n_vertices(), nf = mesh.n_faces();
  if (nv == 0 || nf == 0) throw InvalidInputError("Laplace basis: the mesh has no vertices or no faces");
  if (options.count < 1 || options.count >= nv)
    throw InvalidInputError("Laplace basis: count must be in [1, " + std::to_string(nv - 1) + "], got " +
                            std::to_string(options.count));
  if (!(options.max_cotangent > 0.0) || !std::isfinite(options.max_cotangent))
    throw InvalidInputError("Laplace basis: max_cotangent must be a positive finite number");
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      if (v < 0 || v >= nv) throw InvalidInputError("Laplace basis: face " + std::to_string(f) + " refers to a vertex out of range");
      if (!mesh.V.row(v).allFinite())
        throw InvalidInputError("Laplace basis: vertex " + std::to_string(v) + " has a non-finite coordinate");
    }

  // Unit-area scaling: lengths × 1/sqrt(area), so eigenvalues do not depend on the mesh's size.
  const double area = surface_area(mesh);
  const double diag = bounding_box_diagonal(mesh);
  if (!(area > 0.0)) throw InvalidInputError("Laplace basis: the mesh has zero area");
  const double scale = 1.0 / std::sqrt(area);
  const double eps_area = kDegenerateAreaTolerance * diag * diag;

  Eigen::VectorXd mass = Eigen::VectorXd::Zero(nv);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(9 * static_cast<size_t>(nf));
  int kept = 0;
  for (int f = 0; f < nf; ++f) {
    if (is_degenerate_face(mesh, f, eps_area)) continue;
    ++kept;
    const int v[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = mesh.V.row(v[k]).transpose() * scale;
    const double face_area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    double longest2 = 0.0;
    for (int k = 0; k < 3; ++k) longest2 = std::max(longest2, (p[(k + 1) % 3] - p[(k + 2) % 3]).squaredNorm());
    // cot of the angle at corner k = (e1 · e2) / (2 · area); the area is raised for slivers so
    // that |cot| ≤ max_cotangent (the same bound as the heat method, keeping L semidefinite).
    const double denom = 2.0 * std::max(face_area, longest2 / (2.0 * options.max_cotangent));
    for (int k = 0; k < 3; ++k) {
      const int i = v[(k + 1) % 3], j = v[(k + 2) % 3];
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double w = 0.5 * a.dot(b) / denom;  // half the cotangent of corner k, for edge (i, j)
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
      mass[v[k]] += face_area / 3.0;
    }
  }
  if (kept == 0) throw InvalidInputError("Laplace basis: all " + std::to_string(nf) + " faces are degenerate");
  const double tiny = 1e-12 * mass.sum() / nv;
  for (int i = 0; i < nv; ++i) mass[i] = std::max(mass[i], tiny);
  SpMat L(nv, nv);
  L.setFromTriplets(triplets.begin(), triplets.end());
  L.makeCompressed();

  // Eigenpairs of M^-1/2 L M^-1/2 nearest a small negative shift (L − σM is then definite).
  ScaledShiftSolve op(L, mass);
  const int nev = options.count;
  const int ncv = std::min(nv, std::max(2 * nev + 1, nev + 20));
  const double sigma = -1e-6;
  Spectra::SymEigsShiftSolver<ScaledShiftSolve> eigs(op, nev, ncv, sigma);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, 1e-10, Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw SolverError("Laplace basis: the eigensolver did not converge for " + std::to_string(nev) + " eigenpairs");

  LaplaceBasis basis;
  basis.eigenvalues = eigs.eigenvalues();
  basis.eigenvectors = mass.cwiseSqrt().cwiseInverse().asDiagonal() * eigs.eigenvectors();
  // Each eigenvector's sign is arbitrary; fix it so its largest-magnitude entry is positive
  // (deterministic, and equal for copies of the mesh whose vertices are in the same order).
  for (int c = 0; c < basis.eigenvectors.cols(); ++c) {
    Eigen::Index arg = 0;
    basis.eigenvectors.col(c).cwiseAbs().maxCoeff(&arg);
    if (basis.eigenvectors(arg, c) < 0.0) basis.eigenvectors.col(c) *= -1.0;
  }
  basis.mass = std::move(mass);
  return basis;
}

}  // namespace symcorr
