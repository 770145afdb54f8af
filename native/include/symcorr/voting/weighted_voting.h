#pragma once
/// \file weighted_voting.h
/// \brief Weighted voting of candidate correspondences (thesis 3.4.2).
/// \ingroup voting
///
/// Candidates whose length reaches `min_length_ratio` × the longest candidate
/// vote for each of their pairs. Thesis mode weights each vote by the
/// consistency score 1 / (ICD + ε)^`icd_power` (ε = `icd_epsilon` × the median
/// ICD, so a perfect candidate cannot take all the weight; the thesis uses
/// power 1); electors mode gives every elector weight 1 (Au et al. 2010).
///
/// Beyond the thesis, a thesis-mode weight is also multiplied by
/// exp(−D̄ / `profile_scale`), D̄ the mean distance-profile dissimilarity of the
/// candidate's pairs (features/distance_profile.h): the ICD measures how the
/// matched points sit among each other and cannot tell a quadruped turned by
/// 180° (front legs on hind legs) from the right answer, while the profiles see
/// the unmatched rest of the surface (where the heavy head is).

#include <vector>

#include <Eigen/Core>

#include "symcorr/search/correspondence_search.h"

namespace symcorr {

/// Options of `weighted_voting`.
struct VotingOptions {
  bool weighted = true;            ///< weight by 1/(ICD+ε) (thesis); false: one vote per elector (electors)
  double min_length_ratio = 0.7;   ///< candidates shorter than this × the longest do not vote; default 0.7
  double icd_epsilon = 0.05;       ///< ε as a fraction of the median candidate ICD; default 0.05
  /// Scale of the distance-profile factor exp(−D̄ / scale) of a weighted vote (see the file
  /// comment: it tells a quadruped turned by 180° from the right answer); 0 switches it off.
  /// Default 0.01; docs/engine.md §7.
  double profile_scale = 0.01;
  /// Weight 1/(ICD + ε)^power. The thesis takes the reciprocal (power 1); default 1.5. Hundreds of
  /// leg permutations of an ant vote with ICDs only 10–30 % above the right answer's, and power 1
  /// lets their number win.
  double icd_power = 1.5;
};

/// Votes and the voters.
struct VotingResult {
  Eigen::MatrixXd votes;            ///< #F_P × #F_Q accumulated votes
  std::vector<int> electors;        ///< indices of the voting candidates
  std::vector<double> weight;       ///< weight of each voting candidate (same order)
  double median_icd = 0.0;          ///< median ICD of the voters
};

/// \brief Accumulate the votes of `candidates` (see the file comment). `profile_dissimilarity`
/// (#F_P × #F_Q, optional) holds the pairs' distance-profile dissimilarities; without it, or
/// with `profile_scale` 0, the weights are the thesis's.
/// \throws InvalidInputError if `profile_dissimilarity` is given with another size.
VotingResult weighted_voting(const std::vector<Candidate>& candidates, int n_source, int n_target,
                             const VotingOptions& options = {},
                             const Eigen::MatrixXd* profile_dissimilarity = nullptr);

}  // namespace symcorr
