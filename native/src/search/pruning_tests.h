#pragma once
// Private: the pruning tests of the correspondence search (thesis 3.4.1).
// Each test looks at the new pair (p, q) against the current partial
// correspondence and returns false to cut the branch.
#include <utility>
#include <Eigen/Core>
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
  RowMatrixX3d emb_p, emb_q;     // MDS positions scaled per part to unit RMS radius
};

/// Relative difference |a − b| / mean(a, b) (0 when both are 0).
double relative_difference(double a, double b);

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
/// define a map (nearly singular, or smallest/largest singular value below `min_condition` > 0).
double rotation_distortion(const Eigen::Matrix3Xd& X, const Eigen::Matrix3Xd& Y, double min_condition, bool& ok);

/// MDS positions with each part scaled to unit RMS distance from its centroid.
RowMatrixX3d normalized_embedding(const PreparedShape& S);

}  // namespace symcorr::detail
