#include "symcorr/geodesics/heat_method.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/parallel.h"
#include "symcorr/core/topology.h"
#include "symcorr/core/validate_mesh.h"

namespace symcorr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Right-hand-side columns solved together (bounds the workspace per thread).
constexpr int kBlockColumns = 32;

const char* info_name(Eigen::ComputationInfo info) {
  switch (info) {
    case Eigen::Success: return "success";
    case Eigen::NumericalIssue: return "numerical issue (matrix not positive definite)";
    case Eigen::NoConvergence: return "no convergence";
    case Eigen::InvalidInput: return "invalid input";
  }
  return "unknown";
}

void factor_or_throw(Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& ldlt,
                     const Eigen::SparseMatrix<double>& A, const char* what) {
  ldlt.compute(A);
  if (ldlt.info() != Eigen::Success) {
    std::ostringstream os;
    os << "heat method: factorization of the " << what << " system (" << A.rows() << "x" << A.cols()
       << ") failed: " << info_name(ldlt.info());
    throw SolverError(os.str());
  }
  // LDLT does not fail on indefinite input; SPD systems must have a positive diagonal D.
  const Eigen::VectorXd d = ldlt.vectorD();
  if (d.size() > 0 && !(d.minCoeff() > 0.0 && d.allFinite())) {
    std::ostringstream os;
    os << "heat method: the " << what << " system (" << A.rows() << "x" << A.cols()
       << ") is not positive definite (min pivot " << d.minCoeff() << ")";
    throw SolverError(os.str());
  }
}

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// In-place multi-right-hand-side solve Y ← A⁻¹·Y with a SimplicialLDLT factor
/// (P·A·Pᵀ = L·D·Lᵀ). Eigen's own sparse triangular solve sweeps the factor
/// once per column; with the right-hand sides stored row-major this sweeps it
/// once for all columns, which is ~2.5× faster per column for 20+ columns on
/// large meshes (the solve is memory bound on the factor).
void ldlt_solve_rows(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& ldlt, RowMat& Y) {
  const Eigen::Index n = Y.rows(), k = Y.cols();
  if (n == 0 || k == 0) return;
  const auto& L = ldlt.matrixL().nestedExpression();
  if (k < 3 || !L.isCompressed()) {  // few columns: Eigen's solver is as fast
    Eigen::MatrixXd x = ldlt.solve(Eigen::MatrixXd(Y));
    Y = x;
    return;
  }
  if (ldlt.permutationP().size() > 0) Y = ldlt.permutationP() * Y;
  const double* val = L.valuePtr();
  const auto* inner = L.innerIndexPtr();
  const auto* outer = L.outerIndexPtr();
  const Eigen::VectorXd& D = ldlt.vectorD();
  double* y = Y.data();
  for (Eigen::Index j = 0; j < n; ++j) {  // L z = y (unit lower, strictly lower part stored)
    const double* yj = y + j * k;
    for (auto p = outer[j]; p < outer[j + 1]; ++p) {
      double* yi = y + static_cast<Eigen::Index>(inner[p]) * k;
      const double l = val[p];
      for (Eigen::Index c = 0; c < k; ++c) yi[c] -= l * yj[c];
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {  // D
    const double inv = 1.0 / D[j];
    double* yj = y + j * k;
    for (Eigen::Index c = 0; c < k; ++c) yj[c] *= inv;
  }
  for (Eigen::Index j = n - 1; j >= 0; --j) {  // Lᵀ w = z
    double* yj = y + j * k;
    for (auto p = outer[j]; p < outer[j + 1]; ++p) {
      const double* yi = y + static_cast<Eigen::Index>(inner[p]) * k;
      const double l = val[p];
      for (Eigen::Index c = 0; c < k; ++c) yj[c] -= l * yi[c];
    }
  }
  if (ldlt.permutationPinv().size() > 0) Y = ldlt.permutationPinv() * Y;
}

}  // namespace

// The solver of a larger time step used for columns whose solve failed (n_retried_columns).
struct HeatMethodSolver::Fallback {
  std::once_flag once;
  std::unique_ptr<HeatMethodSolver> solver;
  std::atomic<int> retried{0};
};

HeatMethodSolver::HeatMethodSolver(const TriangleMesh& mesh, const HeatMethodOptions& opts)
    : HeatMethodSolver(mesh, opts, nullptr) {}

HeatMethodSolver::HeatMethodSolver(const TriangleMesh& mesh, const HeatMethodOptions& opts,
                                   std::shared_ptr<const LDLT> poisson)
    : opts_(opts), V_(mesh.V), F_(mesh.F), fallback_(std::make_shared<Fallback>()) {
  if (!(opts.time_factor > 0.0) || !std::isfinite(opts.time_factor))
    throw InvalidInputError("heat method: time_factor must be a positive finite number");
  if (!(opts.max_cotangent > 0.0) || !std::isfinite(opts.max_cotangent))
    throw InvalidInputError("heat method: max_cotangent must be a positive finite number");
  if (opts.num_threads < 0) throw InvalidInputError("heat method: num_threads must be >= 0");
  nv_ = mesh.n_vertices();
  const int nf = mesh.n_faces();
  if (nf == 0) throw InvalidInputError("heat method: the mesh has no faces");

  // --- validation: indices in range, referenced coordinates finite.
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F_(f, k);
      if (v < 0 || v >= nv_) {
        std::ostringstream os;
        os << "heat method: face " << f << " refers to vertex " << v << " but the mesh has " << nv_
           << " vertices";
        throw InvalidInputError(os.str());
      }
      if (!V_.row(v).allFinite()) {
        std::ostringstream os;
        os << "heat method: vertex " << v << " (used by face " << f << ") has a non-finite coordinate";
        throw InvalidInputError(os.str());
      }
    }

  // --- degenerate faces and components.
  const double diag = bounding_box_diagonal(mesh);
  const double eps_area = kDegenerateAreaTolerance * diag * diag;
  kept_.assign(nf, false);
  for (int f = 0; f < nf; ++f) {
    kept_[f] = !is_degenerate_face(mesh, f, eps_area);
    if (!kept_[f]) ++n_skipped_;
  }
  if (n_skipped_ == nf)
    throw InvalidInputError("heat method: all " + std::to_string(nf) + " faces are degenerate");
  const FaceComponents comps = face_components(mesh, kept_);
  n_comp_ = comps.count;
  vertex_comp_ = comps.vertex_component;

  compact_.assign(nv_, -1);
  for (int v = 0; v < nv_; ++v)
    if (vertex_comp_[v] >= 0) {
      compact_[v] = n_act_++;
      active_.push_back(v);
      comp_of_compact_.push_back(vertex_comp_[v]);
    }

  // --- mean edge length and boundary vertices (edges used by exactly one kept face).
  const std::vector<EdgeUse> edges = edge_uses(mesh, kept_);
  double len_sum = 0.0;
  std::vector<bool> is_boundary(n_act_, false);
  for (const EdgeUse& e : edges) {
    len_sum += (V_.row(e.a) - V_.row(e.b)).norm();
    if (e.faces == 1) is_boundary[compact_[e.a]] = is_boundary[compact_[e.b]] = true;
  }
  h_ = len_sum / static_cast<double>(edges.size());
  t_ = opts.time_factor * h_ * h_;
  for (int c = 0; c < n_act_; ++c)
    if (is_boundary[c]) boundary_compact_.push_back(c);

  // --- per-face geometry, Laplacian L = Gᵀ·A'·G and lumped mass. All sparse
  // matrices store their lower triangle only; the interior/Poisson index maps
  // are increasing, so their submatrices stay lower triangular.
  const int nkept = nf - n_skipped_;
  kf_.reserve(nkept);
  kgrad_.reserve(nkept);
  kweight_.reserve(nkept);
  mass_.setZero(n_act_);
  std::vector<Eigen::Triplet<double>> lt;
  lt.reserve(6 * static_cast<size_t>(nkept));
  for (int f = 0; f < nf; ++f) {
    if (!kept_[f]) continue;
    Eigen::Vector3d p[3];
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k) {
      p[k] = V_.row(F_(f, k)).transpose();
      c[k] = compact_[F_(f, k)];
    }
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double area = 0.5 * n.norm();
    const Eigen::Vector3d N = n / n.norm();
    Eigen::Vector3d e[3];
    double lmax2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      e[k] = p[(k + 2) % 3] - p[(k + 1) % 3];  // edge opposite corner k, counter-clockwise
      lmax2 = std::max(lmax2, e[k].squaredNorm());
    }
    // Raising the area in the denominators scales all three cotangents alike,
    // bounding |cot| by max_cotangent while keeping the face stiffness PSD.
    const double weight = std::max(area, lmax2 / (2.0 * opts.max_cotangent));
    Eigen::Matrix3d g;
    for (int k = 0; k < 3; ++k) g.col(k) = N.cross(e[k]) / (2.0 * weight);
    const Eigen::Matrix3d local = weight * (g.transpose() * g);
    for (int i = 0; i < 3; ++i) {
      mass_[c[i]] += area / 3.0;
      for (int j = 0; j < 3; ++j)  // lower triangle only: SimplicialLDLT reads nothing else
        if (c[i] >= c[j]) lt.emplace_back(c[i], c[j], local(i, j));
    }
    kf_.push_back(c);
    kgrad_.push_back(g);
    kweight_.push_back(weight);
  }
  SpMat L(n_act_, n_act_);
  L.setFromTriplets(lt.begin(), lt.end());
  lt.clear();
  lt.shrink_to_fit();

  SpMat heat = t_ * L;
  for (int c = 0; c < n_act_; ++c) heat.coeffRef(c, c) += mass_[c];
  heat.makeCompressed();

  // --- heat factorizations.
  const bool boundary = has_boundary();
  // The Neumann factor is always needed: Dirichlet mode falls back on it in
  // components whose sources all lie on the boundary (they get no Dirichlet heat).
  use_dirichlet_ = boundary && opts.boundary != HeatBoundary::Neumann;
  factor_or_throw(heat_neumann_, heat, "heat (Neumann)");
  if (use_dirichlet_) {
    interior_of_compact_.assign(n_act_, -1);
    for (int c = 0; c < n_act_; ++c)
      if (!is_boundary[c]) {
        interior_of_compact_[c] = static_cast<int>(interior_.size());
        interior_.push_back(c);
      }
    if (!interior_.empty()) {
      std::vector<Eigen::Triplet<double>> dt;
      dt.reserve(heat.nonZeros());
      for (int col = 0; col < heat.outerSize(); ++col)
        for (SpMat::InnerIterator it(heat, col); it; ++it) {
          const int r = interior_of_compact_[it.row()], cc = interior_of_compact_[it.col()];
          if (r >= 0 && cc >= 0) dt.emplace_back(r, cc, it.value());
        }
      const int ni = static_cast<int>(interior_.size());
      SpMat D(ni, ni);
      D.setFromTriplets(dt.begin(), dt.end());
      factor_or_throw(heat_dirichlet_, D, "heat (Dirichlet)");
    }
  }

  // --- Poisson system: L with one pinned vertex (smallest index) per component.
  std::vector<bool> pinned_comp(n_comp_, false);
  poisson_of_compact_.assign(n_act_, -1);
  for (int c = 0; c < n_act_; ++c) {
    const int comp = comp_of_compact_[c];
    if (!pinned_comp[comp]) {
      pinned_comp[comp] = true;  // compact ids follow vertex order: first seen = smallest index
      continue;
    }
    poisson_of_compact_[c] = static_cast<int>(poisson_.size());
    poisson_.push_back(c);
  }
  if (poisson) {
    poisson_ldlt_ = std::move(poisson);  // the fallback solver: same mesh, same factor
  } else {
    std::vector<Eigen::Triplet<double>> pt;
    pt.reserve(L.nonZeros());
    for (int col = 0; col < L.outerSize(); ++col)
      for (SpMat::InnerIterator it(L, col); it; ++it) {
        const int r = poisson_of_compact_[it.row()], cc = poisson_of_compact_[it.col()];
        if (r >= 0 && cc >= 0) pt.emplace_back(r, cc, it.value());
      }
    const int np = static_cast<int>(poisson_.size());
    SpMat P(np, np);
    P.setFromTriplets(pt.begin(), pt.end());
    auto factor = std::make_shared<LDLT>();
    factor_or_throw(*factor, P, "Poisson");
    poisson_ldlt_ = std::move(factor);
  }
}

void HeatMethodSolver::check_source(int s) const {
  if (s < 0 || s >= nv_) {
    std::ostringstream os;
    os << "heat method: source vertex " << s << " is out of range [0, " << nv_ << ")";
    throw InvalidInputError(os.str());
  }
}

void HeatMethodSolver::solve_block(const std::vector<std::vector<int>>& groups, Eigen::Ref<Eigen::MatrixXd> out,
                                   std::vector<char>& broken) const {
  const int k = static_cast<int>(groups.size());
  broken.assign(k, 0);
  if (k == 0) return;
  const bool avg = use_dirichlet_ && opts_.boundary == HeatBoundary::Average;
  // All work arrays are n×k row-major: one row holds the k columns of a vertex.

  // 1. heat right-hand side M·δ (δ = 1 at the sources).
  RowMat rhs = RowMat::Zero(n_act_, k);
  for (int j = 0; j < k; ++j)
    for (int s : groups[j]) {
      const int c = compact_[s];
      if (c >= 0) rhs(c, j) = mass_[c];
    }

  // 2. heat step.
  RowMat u = rhs;
  ldlt_solve_rows(heat_neumann_, u);
  if (use_dirichlet_) {
    // u = 0 on all boundary vertices (as in libigl). A source on the boundary
    // therefore adds no Dirichlet heat: with Average its component falls back
    // to half the Neumann solution automatically; pure Dirichlet uses the
    // Neumann solution in components whose sources all lie on the boundary.
    const int ni = static_cast<int>(interior_.size());
    RowMat ud = RowMat::Zero(n_act_, k);
    if (ni > 0) {
      RowMat b(ni, k);
      for (int i = 0; i < ni; ++i) b.row(i) = rhs.row(interior_[i]);
      ldlt_solve_rows(heat_dirichlet_, b);
      for (int i = 0; i < ni; ++i) ud.row(interior_[i]) = b.row(i);
    }
    if (avg) {
      u = 0.5 * (u + ud);
    } else {
      std::vector<char> has_source(n_comp_), has_interior_source(n_comp_);
      for (int j = 0; j < k; ++j) {
        std::fill(has_source.begin(), has_source.end(), 0);
        std::fill(has_interior_source.begin(), has_interior_source.end(), 0);
        for (int s : groups[j]) {
          const int c = compact_[s];
          if (c < 0) continue;
          has_source[comp_of_compact_[c]] = 1;
          if (interior_of_compact_[c] >= 0) has_interior_source[comp_of_compact_[c]] = 1;
        }
        for (int c = 0; c < n_act_; ++c) {
          const int comp = comp_of_compact_[c];
          if (!has_source[comp] || has_interior_source[comp]) u(c, j) = ud(c, j);
        }
      }
    }
  }

  // 3. normalized negative gradient per face X = −∇u/|∇u|, 4. divergence Gᵀ·A'·X.
  RowMat div = RowMat::Zero(n_act_, k);
  const size_t nk = kf_.size();
  for (size_t f = 0; f < nk; ++f) {
    const Eigen::Vector3i& c = kf_[f];
    const Eigen::Matrix3d& g = kgrad_[f];
    const double* u0 = u.row(c[0]).data();
    const double* u1 = u.row(c[1]).data();
    const double* u2 = u.row(c[2]).data();
    double* d0 = div.row(c[0]).data();
    double* d1 = div.row(c[1]).data();
    double* d2 = div.row(c[2]).data();
    for (int j = 0; j < k; ++j) {
      const Eigen::Vector3d grad = g.col(0) * u0[j] + g.col(1) * u1[j] + g.col(2) * u2[j];
      const double norm = grad.norm();
      if (!(norm > 0.0) || !std::isfinite(norm)) continue;
      const Eigen::Vector3d x = (-kweight_[f] / norm) * grad;
      d0[j] += g.col(0).dot(x);
      d1[j] += g.col(1).dot(x);
      d2[j] += g.col(2).dot(x);
    }
  }

  // 5. Poisson solve L φ = div (pinned vertices keep φ = 0).
  const int np = static_cast<int>(poisson_.size());
  RowMat phi_p(np, k);
  for (int i = 0; i < np; ++i) phi_p.row(i) = div.row(poisson_[i]);
  ldlt_solve_rows(*poisson_ldlt_, phi_p);
  RowMat& phi = div;  // reuse: φ in compact numbering
  phi.setZero();
  for (int i = 0; i < np; ++i) phi.row(poisson_[i]) = phi_p.row(i);

  // 6. per-component shift, clamp, scatter to mesh numbering.
  std::vector<double> shift(static_cast<size_t>(n_comp_) * k, kInf);  // [comp * k + j]
  for (int j = 0; j < k; ++j)
    for (int s : groups[j]) {
      const int c = compact_[s];
      if (c < 0) continue;
      double& sh = shift[static_cast<size_t>(comp_of_compact_[c]) * k + j];
      sh = std::min(sh, phi(c, j));
    }
  out.setConstant(kInf);
  std::vector<int> below(k, 0), reached(k, 0);  // vertices more than h below the source / with a distance
  for (int c = 0; c < n_act_; ++c) {
    const double* sh = shift.data() + static_cast<size_t>(comp_of_compact_[c]) * k;
    const double* pc = phi.row(c).data();
    const int v = active_[c];
    for (int j = 0; j < k; ++j) {
      if (sh[j] == kInf) continue;
      const double d = pc[j] - sh[j];
      if (!std::isfinite(d)) throw SolverError("heat method: the Poisson solve produced a non-finite distance");
      out(v, j) = std::max(d, 0.0);
      ++reached[j];
      if (d < -h_) ++below[j];
    }
  }
  for (int j = 0; j < k; ++j) broken[j] = below[j] > std::max(8, reached[j] / 200);
  for (int j = 0; j < k; ++j)
    for (int s : groups[j])
      if (compact_[s] < 0) out(s, j) = 0.0;  // isolated source: only itself
}

int HeatMethodSolver::n_retried_columns() const { return fallback_ ? fallback_->retried.load() : 0; }

void HeatMethodSolver::retry_broken(const std::vector<std::vector<int>>& groups, const std::vector<char>& broken,
                                    Eigen::Ref<Eigen::MatrixXd> out) const {
  if (retries_left_ <= 0 || !fallback_ || std::none_of(broken.begin(), broken.end(), [](char b) { return b; }))
    return;
  std::call_once(fallback_->once, [&] {
    TriangleMesh m;
    m.V = V_;
    m.F = F_;
    HeatMethodOptions o = opts_;
    o.time_factor *= 4.0;
    o.num_threads = 1;
    fallback_->solver.reset(new HeatMethodSolver(m, o, poisson_ldlt_));  // private constructor
    fallback_->solver->retries_left_ = retries_left_ - 1;
  });
  for (size_t j = 0; j < groups.size(); ++j)
    if (broken[j]) {
      out.col(static_cast<Eigen::Index>(j)) = fallback_->solver->distance(groups[j]);
      ++fallback_->retried;
    }
}

Eigen::VectorXd HeatMethodSolver::distance(const std::vector<int>& sources) const {
  if (sources.empty()) throw InvalidInputError("heat method: no source vertex given");
  for (int s : sources) check_source(s);
  Eigen::MatrixXd out(nv_, 1);
  std::vector<char> broken;
  const std::vector<std::vector<int>> groups{sources};
  solve_block(groups, out, broken);
  retry_broken(groups, broken, out);
  return out.col(0);
}

Eigen::VectorXd HeatMethodSolver::distance(int source) const {
  return distance(std::vector<int>{source});
}

Eigen::MatrixXd HeatMethodSolver::distances(const std::vector<int>& sources) const {
  for (int s : sources) check_source(s);
  const int k = static_cast<int>(sources.size());
  Eigen::MatrixXd out(nv_, k);
  if (k == 0) return out;

  // Each worker solves a contiguous range of columns in blocks of kBlockColumns.
  auto work = [&](int begin, int end) {
    std::vector<std::vector<int>> groups;
    std::vector<char> broken;
    for (int b = begin; b < end; b += kBlockColumns) {
      const int e = std::min(end, b + kBlockColumns);
      groups.clear();
      for (int j = b; j < e; ++j) groups.push_back({sources[j]});
      solve_block(groups, out.middleCols(b, e - b), broken);
      retry_broken(groups, broken, out.middleCols(b, e - b));
    }
  };
  // Ranges of columns over num_threads threads (0 = the hardware's concurrency, at most one per column).
  parallel_ranges(k, opts_.num_threads,
                  [&](long long begin, long long end) { work(static_cast<int>(begin), static_cast<int>(end)); });
  return out;
}

Eigen::MatrixX3d HeatMethodSolver::face_gradients(const Eigen::VectorXd& scalar) const {
  if (scalar.size() != nv_) {
    std::ostringstream os;
    os << "heat method: face_gradients expects " << nv_ << " vertex values, got " << scalar.size();
    throw InvalidInputError(os.str());
  }
  const int nf = static_cast<int>(F_.rows());
  Eigen::MatrixX3d G = Eigen::MatrixX3d::Zero(nf, 3);
  for (int f = 0; f < nf; ++f) {
    if (!kept_[f]) continue;
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = V_.row(F_(f, k)).transpose();
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double n2 = n.squaredNorm();  // (2A)²
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    // ∇φ_k = N×e_k / (2A) = n×e_k / (2A)²
    for (int k = 0; k < 3; ++k) g += scalar[F_(f, k)] * n.cross(p[(k + 2) % 3] - p[(k + 1) % 3]);
    G.row(f) = (g / n2).transpose();
  }
  return G;
}

Eigen::MatrixX3d HeatMethodSolver::face_normals() const {
  const int nf = static_cast<int>(F_.rows());
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(nf, 3);
  for (int f = 0; f < nf; ++f) {
    if (!kept_[f]) continue;
    const Eigen::Vector3d p0 = V_.row(F_(f, 0)).transpose();
    const Eigen::Vector3d n = (V_.row(F_(f, 1)).transpose() - p0).cross(V_.row(F_(f, 2)).transpose() - p0);
    N.row(f) = n.normalized().transpose();
  }
  return N;
}

}  // namespace symcorr
