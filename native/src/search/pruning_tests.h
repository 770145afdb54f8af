#pragma once
// Private: the pruning tests of the correspondence search (thesis 3.4.1).
// Each test looks at the new pair (p, q) against the current partial
// correspondence and returns false to cut the branch.
#include <cmath>
#include <utility>
#include <Eigen/Dense>
#include <vector>

#include "symcorr/search/correspondence_search.h"

namespace symcorr::detail {

/// Shared state of one search.
struct SearchContext {
  const PreparedShape& P;
  const PreparedShape& Q;
  const SearchOptions& opt;
  std::vector<int> match_of_p;   // #F_P target feature or -1 (unassigned / null)
  std::vector<int> match_of_q;   // #F_Q source feature or -1
  std::vector<std::pair<int, int>> matched;  // in assignment order
  std::vector<char> decided;     // per entry of `matched`: its side is decided (search/side_consistency.h)
  RowMatrixX3d emb_p, emb_q;     // MDS positions scaled per part to unit RMS radius
  // Transposes of P/Q.path_length and path_radius: row p of each is then contiguous.
  Eigen::MatrixXd path_length_p_t, path_length_q_t, path_radius_p_t, path_radius_q_t;
};

/// Relative difference |a − b| / mean(a, b) (0 when both are 0).
inline double relative_difference(double a, double b) {
  const double m = 0.5 * (std::abs(a) + std::abs(b));
  return m > 0 ? std::abs(a - b) / m : 0.0;
}

bool test_kind(const SearchContext& c, int p, int q);
bool test_centricity(const SearchContext& c, int p, int q);
bool test_trunk_distance(const SearchContext& c, int p, int q);
bool test_path_length(const SearchContext& c, int p, int q);
bool test_path_radius(const SearchContext& c, int p, int q);
bool test_topology(const SearchContext& c, int p, int q);
bool test_symmetry(const SearchContext& c, int p, int q);
bool test_spatial(const SearchContext& c, int p, int q);
bool test_orientation(const SearchContext& c, int p, int q);

/// Rotation distortion ||A − R||_F of the linear map A taking the columns of X to those of Y (least
/// squares beyond 3 columns), R its polar (closest orthogonal) factor. `ok` is false when X cannot
/// define a map (nearly singular).
double rotation_distortion(const Eigen::Matrix3Xd& X, const Eigen::Matrix3Xd& Y, bool& ok);

/// Whether ||A − R||_F <= tol for a 3×3 map A (R its polar factor), decided from ||A||_F alone when
/// the bounds (||A|| − √3)² <= ||A − R||² <= (||A|| − 1)² + 2 allow.
bool polar_distortion_at_most(const Eigen::Matrix3d& A, double tol);

/// MDS positions with each part scaled to unit RMS distance from its centroid.
RowMatrixX3d normalized_embedding(const PreparedShape& S);

}  // namespace symcorr::detail
