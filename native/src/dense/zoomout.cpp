#include "symcorr/dense/zoomout.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/parallel.h"

namespace symcorr {

std::vector<int> nearest_rows_brute_force(const Eigen::MatrixXd& data, const Eigen::MatrixXd& query) {
  if (data.cols() != query.cols()) throw InvalidInputError("nearest rows: column counts differ");
  std::vector<int> best(static_cast<size_t>(query.rows()), -1);
  if (data.rows() == 0) return best;
  const Eigen::VectorXd data_norm = data.rowwise().squaredNorm();
  constexpr Eigen::Index kBlock = 256;  // query rows per block: bounds the distance block's memory
  const Eigen::Index blocks = (query.rows() + kBlock - 1) / kBlock;
  // Blocks are independent and write their own rows: split them over threads.
  parallel_ranges(blocks, 0, [&](long long first, long long last) {
    for (long long b = first; b < last; ++b) {
      const Eigen::Index start = b * kBlock, rows = std::min(kBlock, query.rows() - start);
      // |d|² − 2 q·d (the query's own norm does not change the argmin)
      const Eigen::MatrixXd score =
          (-2.0 * query.middleRows(start, rows) * data.transpose()).rowwise() + data_norm.transpose();
      for (Eigen::Index r = 0; r < rows; ++r) {
        Eigen::Index arg = 0;
        score.row(r).minCoeff(&arg);  // first minimum: ties go to the lower index
        best[static_cast<size_t>(start + r)] = static_cast<int>(arg);
      }
    }
  });
  return best;
}

namespace {

void check_samples(const std::vector<int>& samples, Eigen::Index n, const char* what) {
  if (samples.empty()) throw InvalidInputError(std::string("zoomout: no ") + what + " samples");
  for (int v : samples)
    if (v < 0 || v >= n) throw InvalidInputError(std::string("zoomout: a ") + what + " sample is out of range");
}

/// Rows `ids` of the first k columns of Φ.
Eigen::MatrixXd rows_of(const Eigen::MatrixXd& phi, const std::vector<int>& ids, int k) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(ids.size()), k);
  for (size_t i = 0; i < ids.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = phi.row(ids[i]).head(k);
  return out;
}

}  // namespace

ZoomOutResult zoomout(const LaplaceBasis& source, const std::vector<int>& source_samples, const LaplaceBasis& target,
                      const std::vector<int>& target_samples, const std::vector<int>& initial,
                      const ZoomOutOptions& options, const std::vector<std::pair<int, int>>& anchors) {
  const int K = options.final_size;
  if (options.start_size < 1 || options.step < 1 || K < options.start_size)
    throw InvalidInputError("zoomout: need 1 <= start_size <= final_size and step >= 1");
  if (K > source.count() || K > target.count())
    throw InvalidInputError("zoomout: final_size " + std::to_string(K) + " exceeds a basis (" +
                            std::to_string(std::min(source.count(), target.count())) + " eigenfunctions)");
  check_samples(source_samples, source.eigenvectors.rows(), "source");
  check_samples(target_samples, target.eigenvectors.rows(), "target");
  if (initial.size() != target_samples.size())
    throw InvalidInputError("zoomout: the initial map needs one source vertex per target sample");
  for (int v : initial)
    if (v < 0 || v >= source.eigenvectors.rows()) throw InvalidInputError("zoomout: the initial map is out of range");

  if (!(options.anchor_share >= 0.0) || !std::isfinite(options.anchor_share))
    throw InvalidInputError("zoomout: anchor_share must be a finite number >= 0");
  std::vector<int> anchor_s, anchor_t;
  for (const auto& [a, b] : anchors) {
    if (a < 0 || a >= source.eigenvectors.rows() || b < 0 || b >= target.eigenvectors.rows())
      throw InvalidInputError("zoomout: an anchor is out of range");
    anchor_s.push_back(a);
    anchor_t.push_back(b);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(target_samples.size());
  const Eigen::Index na = options.anchor_share > 0.0 ? static_cast<Eigen::Index>(anchor_s.size()) : 0;
  const double anchor_weight = na > 0 ? std::sqrt(options.anchor_share * static_cast<double>(m) / static_cast<double>(na)) : 0.0;
  const Eigen::MatrixXd phi_s = rows_of(source.eigenvectors, source_samples, K);  // source samples × K
  const Eigen::MatrixXd phi_t = rows_of(target.eigenvectors, target_samples, K);  // target samples × K
  ZoomOutResult out;
  // images: source vertex ids for the first round, then positions in source_samples.
  // The fit's rows: the target samples, then the weighted anchors (fixed through the rounds).
  Eigen::MatrixXd fit_t(m + na, K), fit_s(m + na, K);
  fit_t.topRows(m) = phi_t;
  fit_s.topRows(m) = rows_of(source.eigenvectors, initial, K);
  if (na > 0) {
    fit_t.bottomRows(na) = anchor_weight * rows_of(target.eigenvectors, anchor_t, K);
    fit_s.bottomRows(na) = anchor_weight * rows_of(source.eigenvectors, anchor_s, K);
  }
  Eigen::MatrixXd C;
  for (int k = options.start_size;; k = std::min(K, k + options.step)) {
    // Functional map of the current point map: least squares  Φ_t[:, :k] C ≈ Φ_s[T, :k].
    const Eigen::MatrixXd At = phi_t.leftCols(k);
    // The anchors (feature vertices, exact only to a feature's size) weigh on the low
    // frequencies, where the sides are decided: their weight falls as (start_size / k)².
    if (na > 0) {
      const double decay = static_cast<double>(options.start_size) / k;
      fit_t.bottomRows(na) = (anchor_weight * decay * decay) * rows_of(target.eigenvectors, anchor_t, K);
      fit_s.bottomRows(na) = (anchor_weight * decay * decay) * rows_of(source.eigenvectors, anchor_s, K);
    }
    C = fit_t.leftCols(k).colPivHouseholderQr().solve(fit_s.leftCols(k));  // k × k, C: rows = target coefficients
    // Point map of the functional map: target sample i → source sample nearest in Φ_s Cᵀ vs Φ_t.
    const Eigen::MatrixXd embedded = phi_s.leftCols(k) * C.transpose();
    out.to_source = nearest_rows_brute_force(embedded, At);
    for (size_t i = 0; i < out.to_source.size(); ++i)
      fit_s.row(static_cast<Eigen::Index>(i)) = phi_s.row(out.to_source[i]);
    ++out.iterations;
    if (k == K) break;
  }
  out.functional_map = C;
  out.to_target = nearest_rows_brute_force(phi_t, phi_s * C.transpose());
  return out;
}

}  // namespace symcorr
