#include "symcorr/embedding/smacof.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "symcorr/core/exceptions.h"

namespace symcorr {
namespace {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

[[noreturn]] void fail(const std::string& msg) { throw InvalidInputError("smacof: " + msg); }

/// Validate the dissimilarities and return a copy symmetrized by averaging.
Eigen::MatrixXd checked_dissimilarities(const Eigen::MatrixXd& d) {
  if (d.rows() != d.cols()) {
    std::ostringstream os;
    os << "the dissimilarity matrix must be square, got " << d.rows() << "x" << d.cols();
    fail(os.str());
  }
  const Eigen::Index n = d.rows();
  double scale = 0.0;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      const double v = d(i, j);
      if (!std::isfinite(v)) {
        std::ostringstream os;
        os << "dissimilarity (" << i << ", " << j << ") is " << v
           << "; infinite or NaN distances usually mean a disconnected input — split it into "
              "connected parts and embed each part separately";
        fail(os.str());
      }
      if (v < 0) {
        std::ostringstream os;
        os << "dissimilarity (" << i << ", " << j << ") = " << v << " is negative";
        fail(os.str());
      }
      scale = std::max(scale, v);
    }
  const double tol = 1e-10 * scale;
  for (Eigen::Index i = 0; i < n; ++i)
    if (d(i, i) > tol) {
      std::ostringstream os;
      os << "diagonal entry (" << i << ", " << i << ") = " << d(i, i) << " is not zero";
      fail(os.str());
    }
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < j; ++i)
      if (std::abs(d(i, j) - d(j, i)) > tol) {
        std::ostringstream os;
        os.precision(17);
        os << "the dissimilarity matrix is not symmetric: (" << i << ", " << j << ") = " << d(i, j) << " but ("
           << j << ", " << i << ") = " << d(j, i);
        fail(os.str());
      }
  Eigen::MatrixXd s = 0.5 * (d + d.transpose());
  s.diagonal().setZero();
  return s;
}

Eigen::MatrixXd checked_weights(const Eigen::MatrixXd& w, Eigen::Index n) {
  if (w.rows() != n || w.cols() != n) {
    std::ostringstream os;
    os << "weights are " << w.rows() << "x" << w.cols() << " but the dissimilarities are " << n << "x" << n;
    fail(os.str());
  }
  double scale = 0.0;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      if (i == j) continue;
      const double v = w(i, j);
      if (!std::isfinite(v) || v < 0) {
        std::ostringstream os;
        os << "weight (" << i << ", " << j << ") = " << v << " is not a finite non-negative number";
        fail(os.str());
      }
      scale = std::max(scale, v);
    }
  const double tol = 1e-10 * scale;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < j; ++i)
      if (std::abs(w(i, j) - w(j, i)) > tol) {
        std::ostringstream os;
        os << "the weight matrix is not symmetric at (" << i << ", " << j << ")";
        fail(os.str());
      }
  Eigen::MatrixXd s = 0.5 * (w + w.transpose());
  s.diagonal().setZero();
  return s;
}

/// Make each column's largest-magnitude entry (lowest index on ties) positive.
void fix_signs(Eigen::MatrixXd& u) {
  for (Eigen::Index c = 0; c < u.cols(); ++c) {
    Eigen::Index best = 0;
    double mag = -1.0;
    for (Eigen::Index r = 0; r < u.rows(); ++r)
      if (std::abs(u(r, c)) > mag) {
        mag = std::abs(u(r, c));
        best = r;
      }
    if (u.rows() > 0 && u(best, c) < 0) u.col(c) = -u.col(c);
  }
}

/// Top-k eigenpairs (descending eigenvalues) of a symmetric matrix.
void top_eigenpairs(const Eigen::MatrixXd& b, int k, int dense_limit, Eigen::VectorXd& values,
                    Eigen::MatrixXd& vectors) {
  const int n = static_cast<int>(b.rows());
  // Lanczos needs k < n and a Krylov space of size ncv with k < ncv <= n.
  if (n > dense_limit && k + 1 < n) {
    const int ncv = std::min(n, std::max(2 * k + 1, 20));
    Spectra::DenseSymMatProd<double> op(b);
    Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double>> eigs(op, k, ncv);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-12, Spectra::SortRule::LargestAlge);
    if (eigs.info() == Spectra::CompInfo::Successful) {
      values = eigs.eigenvalues();
      vectors = eigs.eigenvectors();
      return;
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(b);
  if (es.info() != Eigen::Success) throw SolverError("smacof: the classical-scaling eigen solver failed");
  const int kk = std::min(k, n);
  values.resize(kk);
  vectors.resize(n, kk);
  for (int c = 0; c < kk; ++c) {  // eigenvalues are ascending
    values[c] = es.eigenvalues()[n - 1 - c];
    vectors.col(c) = es.eigenvectors().col(n - 1 - c);
  }
}

/// Classical scaling of validated, symmetric dissimilarities.
Eigen::MatrixXd classical_impl(const Eigen::MatrixXd& delta, int k, int dense_limit) {
  const Eigen::Index n = delta.rows();
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, k);
  if (n <= 1) return x;
  Eigen::MatrixXd b = delta.array().square().matrix();
  const Eigen::VectorXd mean = b.rowwise().mean();  // symmetric: row means == column means
  const double grand = mean.mean();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) b(i, j) = -0.5 * (b(i, j) - mean[i] - mean[j] + grand);
  b = 0.5 * (b + b.transpose()).eval();
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  top_eigenpairs(b, k, dense_limit, values, vectors);
  fix_signs(vectors);
  const double eig_floor = 1e-12 * std::max(0.0, values.size() > 0 ? values[0] : 0.0);
  for (Eigen::Index c = 0; c < values.size(); ++c)
    if (values[c] > eig_floor) x.col(c) = vectors.col(c) * std::sqrt(values[c]);
  // Exact centring (the eigenvectors are orthogonal to 1 only up to roundoff).
  x.rowwise() -= x.colwise().mean();
  return x;
}

/// Connected components of the graph {w_ij > 0}: true when there is one.
bool weight_graph_connected(const Eigen::MatrixXd& w) {
  const Eigen::Index n = w.rows();
  if (n <= 1) return true;
  std::vector<char> seen(n, 0);
  std::vector<Eigen::Index> stack{0};
  seen[0] = 1;
  Eigen::Index count = 1;
  while (!stack.empty()) {
    const Eigen::Index i = stack.back();
    stack.pop_back();
    for (Eigen::Index j = 0; j < n; ++j)
      if (!seen[j] && w(i, j) > 0) {
        seen[j] = 1;
        ++count;
        stack.push_back(j);
      }
  }
  return count == n;
}

/// Moore–Penrose pseudo-inverse of V = diag(W 1) − W.
Eigen::MatrixXd v_pseudo_inverse(const Eigen::MatrixXd& w) {
  const Eigen::Index n = w.rows();
  Eigen::MatrixXd v = -w;
  v.diagonal() = w.rowwise().sum();
  if (weight_graph_connected(w)) {
    // Null space is exactly span(1): V⁺ = (V + 11ᵀ/n)⁻¹ − 11ᵀ/n.
    const double c = 1.0 / static_cast<double>(n);
    Eigen::MatrixXd a = v.array() + c;
    Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
    if (ldlt.info() == Eigen::Success) {
      Eigen::MatrixXd inv = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
      inv.array() -= c;
      return 0.5 * (inv + inv.transpose());
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(v);
  if (es.info() != Eigen::Success) throw SolverError("smacof: the pseudo-inverse of V could not be computed");
  const double lmax = es.eigenvalues().cwiseAbs().maxCoeff();
  const double thr = 1e-10 * std::max(lmax, 1e-300);
  Eigen::VectorXd inv_l = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (es.eigenvalues()[i] > thr) inv_l[i] = 1.0 / es.eigenvalues()[i];
  return es.eigenvectors() * inv_l.asDiagonal() * es.eigenvectors().transpose();
}

/// One pass over all pairs: raw stress of `z` and the product B(z) z.
/// B_ij = −w_ij δ_ij / d_ij (0 when d_ij = 0), B_ii = −Σ_{j≠i} B_ij, so
/// (B z)_i = Σ_{j≠i} (w_ij δ_ij / d_ij) (z_i − z_j).
/// K is the dimension when known at compile time (1..3), else 0 (read from z).
template <int K>
double stress_and_bz_impl(const RowMatrixXd& z, const Eigen::MatrixXd& delta, const Eigen::MatrixXd* w,
                          RowMatrixXd& bz) {
  const Eigen::Index n = z.rows();
  const Eigen::Index k = K > 0 ? K : z.cols();
  bz.setZero(n, k);
  double sigma = 0.0;
  double* const bzd = bz.data();
  const double* const zd = z.data();
  std::vector<double> dyn_diff(K > 0 ? 0 : static_cast<size_t>(k)), dyn_acc(K > 0 ? 0 : static_cast<size_t>(k));
  double fixed_diff[K > 0 ? K : 1], fixed_acc[K > 0 ? K : 1];
  double* diff = K > 0 ? fixed_diff : dyn_diff.data();
  double* acc = K > 0 ? fixed_acc : dyn_acc.data();
  for (Eigen::Index j = 1; j < n; ++j) {
    const double* zj = zd + j * k;
    const double* dcol = delta.data() + j * n;  // column j: δ(i, j) for i < j, contiguous
    const double* wcol = w ? w->data() + j * n : nullptr;
    for (Eigen::Index c = 0; c < k; ++c) acc[c] = 0.0;
    for (Eigen::Index i = 0; i < j; ++i) {
      const double* zi = zd + i * k;
      double d2 = 0.0;
      for (Eigen::Index c = 0; c < k; ++c) {
        diff[c] = zi[c] - zj[c];
        d2 += diff[c] * diff[c];
      }
      const double d = std::sqrt(d2);
      const double dl = dcol[i];
      const double wij = wcol ? wcol[i] : 1.0;
      const double r = d - dl;
      sigma += wij * r * r;
      if (d > 0.0) {
        const double s = wij * dl / d;
        double* bi = bzd + i * k;
        for (Eigen::Index c = 0; c < k; ++c) {
          bi[c] += s * diff[c];
          acc[c] += s * diff[c];
        }
      }
    }
    double* bj = bzd + j * k;
    for (Eigen::Index c = 0; c < k; ++c) bj[c] -= acc[c];
  }
  return sigma;
}

double stress_and_bz(const RowMatrixXd& z, const Eigen::MatrixXd& delta, const Eigen::MatrixXd* w, RowMatrixXd& bz) {
  switch (z.cols()) {
    case 1: return stress_and_bz_impl<1>(z, delta, w, bz);
    case 2: return stress_and_bz_impl<2>(z, delta, w, bz);
    case 3: return stress_and_bz_impl<3>(z, delta, w, bz);
    default: return stress_and_bz_impl<0>(z, delta, w, bz);
  }
}

}  // namespace

Eigen::MatrixXd classical_scaling(const Eigen::MatrixXd& dissimilarities, int dimensions, int dense_eigen_limit) {
  if (dimensions < 1) fail("dimensions must be >= 1, got " + std::to_string(dimensions));
  const Eigen::MatrixXd delta = checked_dissimilarities(dissimilarities);
  return classical_impl(delta, dimensions, dense_eigen_limit);
}

double smacof_stress(const Eigen::MatrixXd& points, const Eigen::MatrixXd& dissimilarities,
                     const Eigen::MatrixXd* weights) {
  const Eigen::Index n = points.rows();
  if (dissimilarities.rows() != n || dissimilarities.cols() != n)
    fail("smacof_stress: the dissimilarity matrix does not match the number of points");
  if (weights && (weights->rows() != n || weights->cols() != n))
    fail("smacof_stress: the weight matrix does not match the number of points");
  double sigma = 0.0;
  for (Eigen::Index j = 1; j < n; ++j)
    for (Eigen::Index i = 0; i < j; ++i) {
      const double r = (points.row(i) - points.row(j)).norm() - dissimilarities(i, j);
      sigma += (weights ? (*weights)(i, j) : 1.0) * r * r;
    }
  return sigma;
}

SmacofResult smacof(const Eigen::MatrixXd& dissimilarities, const SmacofOptions& opts, const Eigen::MatrixXd* weights) {
  if (opts.dimensions < 1) fail("dimensions must be >= 1, got " + std::to_string(opts.dimensions));
  if (opts.max_iterations < 0) fail("max_iterations must be >= 0, got " + std::to_string(opts.max_iterations));
  if (!(opts.relative_tolerance >= 0)) fail("relative_tolerance must be >= 0");
  const Eigen::MatrixXd delta = checked_dissimilarities(dissimilarities);
  const Eigen::Index n = delta.rows();
  const int k = opts.dimensions;
  Eigen::MatrixXd w;
  if (weights) w = checked_weights(*weights, n);
  const Eigen::MatrixXd* wp = weights ? &w : nullptr;

  SmacofResult res;
  if (opts.init == SmacofInit::Given) {
    if (opts.initial_points.rows() != n || opts.initial_points.cols() != k) {
      std::ostringstream os;
      os << "initial_points are " << opts.initial_points.rows() << "x" << opts.initial_points.cols()
         << ", expected " << n << "x" << k;
      fail(os.str());
    }
    if (!opts.initial_points.allFinite()) fail("initial_points contain a non-finite value");
  }
  if (n == 0) {
    res.points.resize(0, k);
    res.converged = true;
    if (opts.record_history) res.stress_history.push_back(0.0);
    return res;
  }

  double eta2 = 0.0;  // Σ_{i<j} w δ²
  for (Eigen::Index j = 1; j < n; ++j)
    for (Eigen::Index i = 0; i < j; ++i) eta2 += (wp ? w(i, j) : 1.0) * delta(i, j) * delta(i, j);

  RowMatrixXd z = (opts.init == SmacofInit::Given) ? RowMatrixXd(opts.initial_points)
                                                    : RowMatrixXd(classical_impl(delta, k, opts.dense_eigen_limit));
  Eigen::MatrixXd vplus;
  if (wp) vplus = v_pseudo_inverse(w);
  else z.rowwise() -= z.colwise().mean();  // unit weights: the transform output is centred anyway

  RowMatrixXd bz, x, bx;
  double sigma = stress_and_bz(z, delta, wp, bz);
  if (opts.record_history) res.stress_history.push_back(sigma);
  bool converged = (sigma == 0.0);
  int it = 0;
  const double inv_n = 1.0 / static_cast<double>(n);
  while (!converged && it < opts.max_iterations) {
    if (wp) x = vplus * bz;  // Guttman transform X⁺ = V⁺ B(Z) Z
    else x = bz * inv_n;     //                  X⁺ = B(Z) Z / n
    const double s = stress_and_bz(x, delta, wp, bx);
    ++it;
    if (opts.record_history) res.stress_history.push_back(s);
    if (!(s <= sigma)) {  // roundoff-level increase (or NaN): keep the better configuration
      converged = true;
      break;
    }
    const double drop = (sigma - s) / sigma;
    z.swap(x);
    bz.swap(bx);
    sigma = s;
    if (sigma == 0.0 || drop < opts.relative_tolerance) converged = true;
  }
  z.rowwise() -= z.colwise().mean();  // transforms are centred up to roundoff; make it exact
  res.points = z;
  res.stress = smacof_stress(res.points, delta, wp);
  res.normalized_stress = eta2 > 0 ? res.stress / eta2 : 0.0;
  res.iterations = it;
  res.converged = converged;
  return res;
}

}  // namespace symcorr
