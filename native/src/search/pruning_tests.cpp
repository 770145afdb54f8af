#include "pruning_tests.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "symcorr/search/side_consistency.h"

namespace symcorr::detail {


bool test_kind(const SearchContext& c, int p, int q) {
  const NodeKind kp = c.P.features[p].kind, kq = c.Q.features[q].kind;
  if (kp != kq && (kp == NodeKind::End || kq == NodeKind::End)) return false;
  // Sub-skeletons must have a comparable share of their skeleton's length: a prop cut off
  // by a weak connecter (a small share) does not match a limb of a one-piece figure.
  return relative_difference(c.P.part_share[p], c.Q.part_share[q]) <= c.opt.part_share_tolerance;
}

bool test_centricity(const SearchContext& c, int p, int q) {
  return relative_difference(c.P.centricity[p], c.Q.centricity[q]) <= c.opt.centricity_tolerance;
}

bool test_trunk_distance(const SearchContext& c, int p, int q) {
  const double a = c.P.trunk[p], b = c.Q.trunk[q];
  if (!std::isfinite(a) || !std::isfinite(b)) return true;  // no dominating core on one side
  // Axes broken differently (one core path here, two there) make trunk distances incomparable.
  if (c.opt.trunk_same_core_count && c.P.structure.core_paths.size() != c.Q.structure.core_paths.size()) return true;
  // Cores of very different extent (one shape's symmetry axis covers the spine, the other's only
  // the shoulders) make trunk distances incomparable.
  if (!std::isfinite(c.P.core_share) || !std::isfinite(c.Q.core_share) ||
      relative_difference(c.P.core_share, c.Q.core_share) > c.opt.trunk_core_share_tolerance)
    return true;
  // Core nodes themselves have trunk distance 0 on both sides.
  if (a == 0.0 && b == 0.0) return true;
  return relative_difference(a, b) <= c.opt.trunk_tolerance;
}

namespace {

// Whether the relative difference of M_P(p, pj) and M_Q(q, qj) stays within `tol` for every
// matched (pj, qj). A pair with a non-finite value (no path: across a weak connecter) on both
// sides is skipped; on one side only, it fails when `finite_on_both` is set, else it is skipped.
// Takes the transposes, so that row p of M is the contiguous column p.
bool paths_agree(const Eigen::MatrixXd& MP_t, const Eigen::MatrixXd& MQ_t, const SearchContext& c, int p, int q,
                 double tol, bool finite_on_both = false) {
  const double* a_col = MP_t.data() + static_cast<Eigen::Index>(p) * MP_t.rows();
  const double* b_col = MQ_t.data() + static_cast<Eigen::Index>(q) * MQ_t.rows();
  for (const auto& [pj, qj] : c.matched) {
    const double a = a_col[pj], b = b_col[qj];
    const bool fa = std::isfinite(a), fb = std::isfinite(b);
    if (!fa || !fb) {
      if (finite_on_both && fa != fb) return false;
      continue;
    }
    if (relative_difference(a, b) > tol) return false;
  }
  return true;
}

}  // namespace

bool test_path_length(const SearchContext& c, int p, int q) {
  return paths_agree(c.path_length_p_t, c.path_length_q_t, c, p, q, c.opt.path_length_tolerance,
                     c.opt.part_consistency);
}

bool test_path_radius(const SearchContext& c, int p, int q) {
  return paths_agree(c.path_radius_p_t, c.path_radius_q_t, c, p, q, c.opt.path_radius_tolerance);
}

bool test_topology(const SearchContext& c, int p, int q) {
  const int pi = c.P.closest_junction[p], qj = c.Q.closest_junction[q];
  if (pi < 0 || qj < 0) return true;
  const int mp = c.match_of_p[pi], mq = c.match_of_q[qj];
  // Both closest junctions are matched (to something) but not to each other.
  if (mp >= 0 && mq >= 0 && mp != qj) return false;
  return true;
}

bool test_symmetry(const SearchContext& c, int p, int q) {
  // Pair test: the symmetric partners, when both matched, must be matched to each other.
  const int ps = c.P.partner[p], qs = c.Q.partner[q];
  if (ps >= 0 && qs >= 0) {
    const int m1 = c.match_of_p[ps], m2 = c.match_of_q[qs];
    if (m1 >= 0 && m2 >= 0 && m1 != qs) return false;
  }
  // Core test: the symmetry cores, when both matched, must be matched to each other.
  const int pc = c.P.symmetry_core[p], qc = c.Q.symmetry_core[q];
  if (pc >= 0 && qc >= 0) {
    const int m1 = c.match_of_p[pc], m2 = c.match_of_q[qc];
    if (m1 >= 0 && m2 >= 0 && m1 != qc) return false;
  }
  return true;
}

RowMatrixX3d normalized_embedding(const PreparedShape& S) {
  RowMatrixX3d X = S.embedding.positions;
  const int parts = S.embedding.n_parts;
  std::vector<double> ss(parts, 0.0);
  std::vector<int> cnt(parts, 0);
  for (int i = 0; i < X.rows(); ++i) {
    ss[S.embedding.part[i]] += X.row(i).squaredNorm();
    ++cnt[S.embedding.part[i]];
  }
  for (int i = 0; i < X.rows(); ++i) {
    const int p = S.embedding.part[i];
    const double rms = cnt[p] ? std::sqrt(ss[p] / cnt[p]) : 1.0;
    if (rms > 0) X.row(i) /= rms;
  }
  return X;
}

// spatial_map for exactly 3 columns, with fixed-size matrices (same decisions and map).
Eigen::Matrix3d spatial_map3(const Eigen::Matrix3d& X, const Eigen::Matrix3d& Y, bool& ok) {
  ok = false;
  const double scale = X.colwise().norm().maxCoeff();
  // sqrt(det(X Xᵀ)) = |det X| for a square X.
  if (!(scale > 0) || std::abs(X.determinant()) < 1e-3 * scale * scale * scale) return Eigen::Matrix3d::Zero();
  ok = true;
  return Y * X.inverse();
}

// The linear map A = Y Xᵀ (X Xᵀ)⁻¹ taking the columns of X to those of Y (least squares when there
// are more than 3 columns; with 3 it is Y X⁻¹, computed with fixed-size matrices: the default,
// at every node of the search tree). `ok` is false when X cannot define a map: sqrt(det(X Xᵀ))
// (= |det X| for 3 columns) below 1e-3 × the longest column cubed.
Eigen::Matrix3d spatial_map(const Eigen::Ref<const Eigen::Matrix3Xd>& X, const Eigen::Ref<const Eigen::Matrix3Xd>& Y,
                            bool& ok) {
  if (X.cols() == 3) return spatial_map3(X, Y, ok);
  ok = false;
  const Eigen::Matrix3d XXt = X * X.transpose();
  const double scale = X.colwise().norm().maxCoeff();
  if (!(scale > 0) || std::sqrt(std::max(0.0, XXt.determinant())) < 1e-3 * scale * scale * scale)
    return Eigen::Matrix3d::Zero();
  ok = true;
  return (Y * X.transpose()) * XXt.inverse();
}

// ||A − R||_F with R = U Vᵀ (from A = U Σ Vᵀ) the polar factor, the closest orthogonal matrix. The
// thesis multiplies R by −1 when det R = −1 to ignore global flips; in 3-D −R is not the reflection,
// so we keep R itself (rotation or reflection): the MDS frames are only defined up to a reflection,
// and left/right is decided by the orientation test. A − R = U (Σ − I) Vᵀ, so
// ||A − R||_F = sqrt(Σ_i (σ_i − 1)²): only the singular values are needed, the square roots of the
// eigenvalues of AᵀA (closed form for 3×3).
double polar_distortion(const Eigen::Matrix3d& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(A.transpose() * A, Eigen::EigenvaluesOnly);
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double sigma = std::sqrt(std::max(0.0, eig.eigenvalues()(i)));
    sum += (sigma - 1.0) * (sigma - 1.0);
  }
  return std::sqrt(sum);
}

// Whether ||A − R||_F <= tol. With a = ||A||_F, ||A − R||² = a² − 2 Σσ_i + 3 and a <= Σσ_i <= √3 a,
// so (a − √3)² <= ||A − R||² <= (a − 1)² + 2: most maps are decided without the eigenvalues (this
// test runs at every node of the search tree).
bool polar_distortion_at_most(const Eigen::Matrix3d& A, double tol) {
  const double a = A.norm(), t2 = tol * tol;
  if ((a - std::sqrt(3.0)) * (a - std::sqrt(3.0)) > t2) return false;
  if ((a - 1.0) * (a - 1.0) + 2.0 <= t2) return true;
  return polar_distortion(A) <= tol;
}

double rotation_distortion(const Eigen::Matrix3Xd& X, const Eigen::Matrix3Xd& Y, bool& ok) {
  const Eigen::Matrix3d A = spatial_map(X, Y, ok);
  return ok ? polar_distortion(A) : 0.0;
}

// |det[a, b, c]| / (|a| |b| |c|), in [0, 1]: 1 for orthogonal vectors, 0 for coplanar ones.
double normalized_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double n = a.norm() * b.norm() * c.norm();
  return n > 0 ? std::abs(a.dot(b.cross(c))) / n : 0.0;
}

bool test_spatial(const SearchContext& c, int p, int q) {
  const int np = c.P.features[p].node, nq = c.Q.features[q].node;
  const int part_p = c.P.embedding.part[np], part_q = c.Q.embedding.part[nq];
  // An embedding that could not be made nearly isometric (many long thin branches folded onto
  // each other: ants, octopuses) says nothing reliable about the configuration.
  if (c.opt.spatial_max_stress > 0) {
    const auto& sp = c.P.embedding.part_normalized_stress;
    const auto& sq = c.Q.embedding.part_normalized_stress;
    if ((part_p < static_cast<int>(sp.size()) && sp[part_p] > c.opt.spatial_max_stress) ||
        (part_q < static_cast<int>(sq.size()) && sq[part_q] > c.opt.spatial_max_stress))
      return true;
  }
  // Reference feature pairs, in order: the symmetric partners and the core nodes (thesis mode),
  // then the matches from the latest back; each used once, in the same MDS part on both sides, at
  // most `spatial_references` of them.
  std::pair<int, int> hyp[2];
  int n_hyp = 0;
  if (c.opt.mode == MatchMode::Thesis) {
    // The partner and core vectors are hypotheses (p's partner corresponds to q's partner), used
    // whatever the partial correspondence says of them (the thesis).
    const int ps = c.P.partner[p], qs = c.Q.partner[q];
    if (ps >= 0 && qs >= 0) hyp[n_hyp++] = {ps, qs};
    const int pc = c.P.core_feature[p], qc = c.Q.core_feature[q];
    if (pc >= 0 && qc >= 0 && pc != p && qc != q) hyp[n_hyp++] = {pc, qc};
  }
  const int n_refs = n_hyp + static_cast<int>(c.matched.size());
  const int limit = c.opt.spatial_references > 0 ? std::max(3, c.opt.spatial_references) : 1 << 30;
  const int max_cols = std::min(limit, n_refs);
  // Fill X, Y with the reference vectors; decide on the first `cols` of them.
  auto decide = [&](auto& X, auto& Y) {
    int cols = 0;
    for (int i = 0; i < n_refs && cols < max_cols; ++i) {
      const std::pair<int, int> r = i < n_hyp ? hyp[i] : c.matched[c.matched.size() - 1 - (i - n_hyp)];
      const auto [a, b] = r;
      const int na = c.P.features[a].node, nb = c.Q.features[b].node;
      if (c.P.embedding.part[na] != part_p || c.Q.embedding.part[nb] != part_q || a == p || b == q) continue;
      // Matches are distinct; only a hypothesis can repeat an earlier reference.
      bool seen = false;
      for (int j = 0; j < std::min(i, n_hyp) && !seen; ++j) seen = hyp[j] == r;
      if (seen) continue;
      X.col(cols) = (c.emb_p.row(na) - c.emb_p.row(np)).transpose();
      Y.col(cols) = (c.emb_q.row(nb) - c.emb_q.row(nq)).transpose();
      ++cols;
    }
    if (cols < 3) return true;  // not enough structure yet
    bool ok1 = false, ok2 = false;
    const double tol = c.opt.rotation_distortion_tolerance;
    // With `spatial_flat_volume`, a nearly flat frame (four feet on one ground plane) cannot be
    // inverted reliably: only the map *from* the other frame is checked.
    bool forward = true, backward = c.opt.spatial_both_directions;
    if (c.opt.spatial_flat_volume > 0 && cols == 3) {
      const bool flat_p = normalized_volume(X.col(0), X.col(1), X.col(2)) < c.opt.spatial_flat_volume;
      const bool flat_q = normalized_volume(Y.col(0), Y.col(1), Y.col(2)) < c.opt.spatial_flat_volume;
      if (flat_p && flat_q) return true;
      if (flat_q) backward = false;
      if (flat_p) forward = false, backward = true;
    }
    // A map that cannot be built (its source frame is near-singular) makes the test pass.
    Eigen::Matrix3d A_pq, A_qp;
    if (forward) A_pq = spatial_map(X.leftCols(cols), Y.leftCols(cols), ok1);
    if (backward) A_qp = spatial_map(Y.leftCols(cols), X.leftCols(cols), ok2);
    if ((forward && !ok1) || (backward && !ok2)) return true;
    return (!forward || polar_distortion_at_most(A_pq, tol)) && (!backward || polar_distortion_at_most(A_qp, tol));
  };
  // Up to 16 columns on the stack (the default uses 3), more on the heap.
  if (max_cols <= 16) {
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, 16> X(3, max_cols), Y(3, max_cols);
    return decide(X, Y);
  }
  Eigen::Matrix3Xd X(3, max_cols), Y(3, max_cols);
  return decide(X, Y);
}

bool test_orientation(const SearchContext& c, int p, int q) {
  // The evidence that holds across poses first (search/side_consistency.h): the limbs' bends, and
  // the relations to matches whose sides are decided. The canonical forms' handedness of the
  // extremities follows the pose (FAUST 041): asked only where that is silent.
  const SideEvidence side = side_evidence(c.P, c.Q, p, q, c.matched, c.decided);
  if (side.decided()) return side.consistent();
  if (!c.P.oriented || !c.Q.oriented || c.matched.size() < 2) return true;
  if (p >= static_cast<int>(c.P.orientation_node.size()) || q >= static_cast<int>(c.Q.orientation_node.size()))
    return true;  // a shape prepared without orientation frames
  if (!c.P.orientation_node[p] || !c.Q.orientation_node[q]) return true;
  const double conf = c.opt.orientation_confidence;
  const int k = static_cast<int>(c.matched.size());
  const bool have_roots = c.opt.orientation_roots_when_undecided && !c.P.root_handedness.empty() &&
                          !c.Q.root_handedness.empty();
  int agree = 0, disagree = 0;
  auto count = [&](bool roots) {
    for (int i = 0; i < k; ++i)
      for (int j = i + 1; j < k; ++j) {
        const auto [pi, qi] = c.matched[i];
        const auto [pj, qj] = c.matched[j];
        const int vote = triple_vote(c.P, c.Q, roots, p, pi, pj, q, qi, qj, conf);  // junctions give 0
        agree += vote > 0;
        disagree += vote < 0;
      }
  };
  // The canonical forms' handedness; the limbs' roots where a shape's form is undecided or where
  // no triple of these pairs has a confident handedness in both forms.
  const bool undecided_form = !c.P.canonical_form_decided || !c.Q.canonical_form_decided;
  count(have_roots && undecided_form);
  if (have_roots && !undecided_form && agree == 0 && disagree == 0) count(true);
  // Disagreements may not outnumber agreements.
  return disagree <= agree;
}

}  // namespace symcorr::detail
