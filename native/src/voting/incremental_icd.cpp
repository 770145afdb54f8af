#include "symcorr/voting/incremental_icd.h"

#include "icd_terms.h"

namespace symcorr {

using namespace icd_detail;

IncrementalIcd::IncrementalIcd(const IntersectionConfiguration& source, const IntersectionConfiguration& target)
    : source_(&source), target_(&target) {
  check_compatible(source, target);
  degenerate_ = source.options().include_degenerate;
}

void IncrementalIcd::truncate(std::size_t n) {
  if (n >= path_.size()) return;
  path_.resize(n);
  raw_.resize(n + 1);
  pairs_at_.resize(n + 1);
}

double IncrementalIcd::push(std::pair<int, int> match) {
  check_match(*source_, *target_, match);
  const std::size_t k = path_.size();
  const std::size_t n_old = pairs_at_[k];
  // The same pairs, in the same order, as `icd_increment` builds: the old ones, then (new, a)
  // for every earlier position a, then (new, new) with degenerate terms.
  const std::size_t n_new = k + (degenerate_ ? 1 : 0);
  const std::size_t n = n_old + n_new;
  for (auto* v : {&ps_, &pt_}) v->resize(n);
  for (auto* v : {&rs_, &rt_}) v->resize(n);
  f_.resize(n);
  PairList L{static_cast<int>(n_old), ps_.data(), pt_.data(), rs_.data(), rt_.data(), f_.data()};
  for (std::size_t a = 0; a < k; ++a) push_pair(L, match.first, path_[a].first, match.second, path_[a].second, 2.0);
  if (degenerate_) push_pair(L, match.first, match.first, match.second, match.second, 1.0);
  const double* S = source_->table().data();
  const double* T = target_->table().data();
  double total = 0.0;
  for (int u = static_cast<int>(n_old); u < L.n; ++u) {
    const double row = row_sum(S, T, L, u);  // with the old pairs and the earlier new ones
    total += L.f[u] * (2.0 * row + L.f[u] * term(S, T, L, u, u));
  }
  terms_ += static_cast<long long>(n_new * n_old + n_new * (n_new + 1) / 2);
  path_.push_back(match);
  raw_.push_back(raw_.back() + total);
  pairs_at_.push_back(n);
  return total;
}

}  // namespace symcorr
