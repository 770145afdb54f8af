#pragma once
/// \file weighted_voting.h
/// \brief Weighted voting of candidate correspondences (thesis 3.4.2).
/// \ingroup voting
///
/// Candidates whose length reaches `min_length_ratio` × the longest candidate
/// vote for each of their pairs. Thesis mode weights each vote by the
/// consistency score 1 / (ICD + ε) (ε = `icd_epsilon` × the median ICD, so a
/// perfect candidate cannot take all the weight); electors mode gives every
/// elector weight 1 (Au et al. 2010).

#include <vector>

#include <Eigen/Core>

#include "symcorr/search/correspondence_search.h"

namespace symcorr {

/// Options of `weighted_voting`.
struct VotingOptions {
  bool weighted = true;            ///< weight by 1/(ICD+ε) (thesis); false: one vote per elector (electors)
  double min_length_ratio = 0.7;   ///< candidates shorter than this × the longest do not vote; default 0.7
  double icd_epsilon = 0.05;       ///< ε as a fraction of the median candidate ICD; default 0.05
};

/// Votes and the voters.
struct VotingResult {
  Eigen::MatrixXd votes;            ///< #F_P × #F_Q accumulated votes
  std::vector<int> electors;        ///< indices of the voting candidates
  std::vector<double> weight;       ///< weight of each voting candidate (same order)
  double median_icd = 0.0;          ///< median ICD of the voters
};

/// \brief Accumulate the votes of `candidates` (see the file comment).
VotingResult weighted_voting(const std::vector<Candidate>& candidates, int n_source, int n_target,
                             const VotingOptions& options = {});

}  // namespace symcorr
