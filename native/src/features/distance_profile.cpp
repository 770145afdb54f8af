#include "symcorr/features/distance_profile.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "symcorr/core/exceptions.h"

namespace symcorr {

Eigen::MatrixXd distance_profiles(const TriangleMesh& mesh, const Eigen::MatrixXd& D,
                                  const DistanceProfileOptions& o) {
  if (o.bins < 2 || !(o.range > 0) || !std::isfinite(o.range))
    throw InvalidInputError("distance profile: bins must be >= 2 and range a positive number");
  if (D.rows() != mesh.n_vertices())
    throw InvalidInputError("distance profile: " + std::to_string(D.rows()) + " distance rows for " +
                            std::to_string(mesh.n_vertices()) + " vertices");
  const Eigen::VectorXd area = vertex_areas(mesh);
  const int B = o.bins;
  const double step = o.range / (B - 1);
  Eigen::MatrixXd out = Eigen::MatrixXd::Ones(D.cols(), B);
  for (Eigen::Index p = 0; p < D.cols(); ++p) {
    double total = 0, weighted = 0;
    for (Eigen::Index v = 0; v < D.rows(); ++v) {
      const double d = D(v, p);
      if (!std::isfinite(d) || area[v] <= 0) continue;
      total += area[v];
      weighted += area[v] * d;
    }
    if (!(total > 0) || !(weighted > 0)) continue;
    const double mean = weighted / total;
    // Bucket b holds the area whose normalized distance x has ceil(x / step) = b, so that
    // F(t_k) = sum of buckets 0..k; beyond the range the area counts only in the total.
    std::vector<double> bucket(B, 0.0);
    for (Eigen::Index v = 0; v < D.rows(); ++v) {
      const double d = D(v, p);
      if (!std::isfinite(d) || area[v] <= 0) continue;
      const double b = std::ceil(std::max(d, 0.0) / mean / step - 1e-12);
      if (b < B) bucket[static_cast<int>(std::max(b, 0.0))] += area[v];
    }
    double acc = 0;
    for (int k = 0; k < B; ++k) {
      acc += bucket[k];
      out(p, k) = std::min(1.0, acc / total);
    }
  }
  return out;
}

Eigen::MatrixXd profile_dissimilarity(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  if (A.cols() != B.cols())
    throw InvalidInputError("profile dissimilarity: profiles with " + std::to_string(A.cols()) + " and " +
                            std::to_string(B.cols()) + " samples");
  Eigen::MatrixXd out(A.rows(), B.rows());
  for (Eigen::Index p = 0; p < A.rows(); ++p)
    for (Eigen::Index q = 0; q < B.rows(); ++q)
      out(p, q) = A.cols() > 0 ? (A.row(p) - B.row(q)).cwiseAbs().mean() : 0.0;
  return out;
}

}  // namespace symcorr
