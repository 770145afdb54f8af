#include "symcorr/voting/weighted_voting.h"

#include <algorithm>
#include <cmath>

#include "symcorr/core/exceptions.h"

namespace symcorr {

VotingResult weighted_voting(const std::vector<Candidate>& cands, int m, int n, const VotingOptions& o,
                             const Eigen::MatrixXd* profile) {
  if (profile && (profile->rows() != m || profile->cols() != n))
    throw InvalidInputError("weighted voting: profile dissimilarity matrix of the wrong size");
  const bool use_profile = o.weighted && profile && o.profile_scale > 0;
  VotingResult r;
  r.votes = Eigen::MatrixXd::Zero(m, n);
  size_t longest = 0;
  for (const auto& c : cands) longest = std::max(longest, c.matches.size());
  if (longest == 0) return r;
  const double min_len = o.min_length_ratio * static_cast<double>(longest);
  std::vector<double> icds;
  for (size_t i = 0; i < cands.size(); ++i)
    if (cands[i].matches.size() >= min_len) {
      r.electors.push_back(static_cast<int>(i));
      icds.push_back(cands[i].icd);
    }
  if (icds.empty()) return r;
  std::vector<double> sorted = icds;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  r.median_icd = sorted[sorted.size() / 2];
  const double eps = std::max(o.icd_epsilon * r.median_icd, 1e-12);
  for (size_t k = 0; k < r.electors.size(); ++k) {
    double w = o.weighted ? std::pow(icds[k] + eps, -o.icd_power) : 1.0;
    const auto& matches = cands[r.electors[k]].matches;
    if (use_profile && !matches.empty()) {
      double mean = 0;
      for (const auto& [p, q] : matches) mean += (*profile)(p, q);
      w *= std::exp(-mean / static_cast<double>(matches.size()) / o.profile_scale);
    }
    r.weight.push_back(w);
    for (const auto& [p, q] : matches) r.votes(p, q) += w;
  }
  return r;
}

}  // namespace symcorr
