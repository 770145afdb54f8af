#pragma once
/// \file distance_profile.h
/// \brief Geodesic distance profile of a feature point (beyond the thesis).
/// \ingroup features
///
/// The profile of a surface point x is the area-weighted cumulative distribution
/// of the geodesic distances d(x, y) over all surface points y, each distance
/// divided by their area-weighted mean (the point's unnormalized centricity):
///
///     F_x(t) = area{ y : d(x, y) / mean_y d(x, y) <= t } / area,
///
/// sampled at `bins` evenly spaced t in [0, range]. Dividing by the mean makes
/// it scale-free and leaves the *shape* of the distribution, which says where
/// the surface's mass lies as seen from x. It tells apart points whose mean
/// distances agree: a quadruped's front paw sees the heavy head at about a leg
/// and a neck, a hind paw sees it at a leg, the body and a neck, while the
/// centricity of both is nearly the same. This is what separates a correct
/// correspondence from one turned by 180° (front legs on hind legs), which the
/// skeleton tests and the intersection-configuration distance accept alike
/// (docs/engine.md, section 7). Pose changes bend the surface without
/// stretching it, so the profile of a point is nearly pose invariant.
///
/// Surface points a feature cannot reach (other mesh components) are left out.

#include <Eigen/Core>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Sampling of the profiles.
struct DistanceProfileOptions {
  int bins = 64;       ///< samples of the distribution; must be >= 2; default 64
  double range = 3.0;  ///< largest normalized distance sampled (multiples of the mean); must be > 0; default 3
};

/// \brief Profiles of the points whose geodesic distances are the columns of
/// `distances` (#V × #P, +inf where unreachable): a #P × bins matrix, row p the
/// distribution F of column p at t_k = k · range / (bins − 1). A column with no
/// finite positive distance gives a row of ones (all mass at distance 0).
/// \throws InvalidInputError if `distances` does not have one row per mesh vertex
/// or the options are out of range.
Eigen::MatrixXd distance_profiles(const TriangleMesh& mesh, const Eigen::MatrixXd& distances,
                                  const DistanceProfileOptions& options = {});

/// \brief Dissimilarity of every pair of profiles: entry (p, q) is the mean over the
/// samples of |A(p, ·) − B(q, ·)| (the 1-D earth mover's distance divided by the
/// range). 0 for equal distributions, at most 1.
/// \throws InvalidInputError if the two matrices have different numbers of columns.
Eigen::MatrixXd profile_dissimilarity(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

}  // namespace symcorr
