#include "symcorr/refine/sa_iteration.h"

#include "symcorr/core/option_checks.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

namespace symcorr {

void validate_options(const SAOptions& o) {
  check_option("sa_iterations", o.max_iterations, 0, 1e6);
  check_option("min_vote_share", o.min_vote_share, 0, 1);
  check_option("sa_max_work", static_cast<double>(o.max_work), 1, 1e15);
}
namespace {

struct Correspondence {
  std::vector<int> q_of_p, p_of_q;
  std::vector<int> source_path;  // per source feature: candidate that brought the pair (-1)
  Correspondence(int m, int n) : q_of_p(m, -1), p_of_q(n, -1), source_path(m, -1) {}
  std::vector<std::pair<int, int>> pairs() const {
    std::vector<std::pair<int, int>> out;
    for (int p = 0; p < static_cast<int>(q_of_p.size()); ++p)
      if (q_of_p[p] >= 0) out.push_back({p, q_of_p[p]});
    return out;
  }
  void add_path(const Candidate& c, int id) {
    for (const auto& [p, q] : c.matches)
      if (q_of_p[p] < 0 && p_of_q[q] < 0) {
        q_of_p[p] = q;
        p_of_q[q] = p;
        source_path[p] = id;
      }
  }
  void remove_path(int id) {
    for (int p = 0; p < static_cast<int>(q_of_p.size()); ++p)
      if (source_path[p] == id) {
        p_of_q[q_of_p[p]] = -1;
        q_of_p[p] = -1;
        source_path[p] = -1;
      }
  }
};

double global_score(const Correspondence& c, const Eigen::MatrixXd& vhat, double icd_ref,
                    const IntersectionConfiguration& a, const IntersectionConfiguration& b, double* icd_out) {
  const auto pairs = c.pairs();
  double s = 0;
  for (const auto& [p, q] : pairs) s += vhat(p, q);
  const double icd = pairs.size() >= 2 ? icd_normalized(a, b, pairs) : 0.0;
  if (icd_out) *icd_out = icd;
  return s / (1.0 + icd / std::max(icd_ref, 1e-12));
}

void finish(SAResult& r, const Eigen::MatrixXd& votes, const SAOptions& o) {
  std::vector<std::pair<int, int>> kept;
  for (const auto& [p, q] : r.matches) {
    const double row = votes.row(p).sum();
    const double share = row > 0 ? votes(p, q) / row : 0.0;
    if (share < o.min_vote_share) continue;
    kept.push_back({p, q});
    r.score.push_back(share);
  }
  r.matches = kept;
}

}  // namespace

SAResult sa_iteration(const std::vector<Candidate>& cands, const VotingResult& v, const IntersectionConfiguration& a,
                      const IntersectionConfiguration& b, const SAOptions& o,
                      const CorrespondenceFilter& admissible) {
  SAResult r;
  auto allowed = [&](const Correspondence& c) { return !admissible || admissible(c.pairs()); };
  const int m = static_cast<int>(v.votes.rows()), n = static_cast<int>(v.votes.cols());
  if (v.electors.empty() || v.votes.maxCoeff() <= 0) return r;
  const Eigen::MatrixXd vhat = v.votes / v.votes.maxCoeff();
  // Rank the voting paths by total correspondence score.
  std::vector<int> ranked = v.electors;
  std::vector<double> total(cands.size(), 0.0);
  for (int id : ranked)
    for (const auto& [p, q] : cands[id].matches) total[id] += v.votes(p, q);
  std::stable_sort(ranked.begin(), ranked.end(), [&](int x, int y) { return total[x] > total[y]; });
  // Initial correspondence: paths in rank order under the 1-1 rule until every source feature is
  // covered. With partial matching that point is usually never reached (props, unmatched limbs),
  // so a path joins only when it brings a new pair and does not lower the global score, and at
  // most `max_iterations` paths are tried; otherwise the whole ranked list would be merged.
  Correspondence cur(m, n);
  std::vector<bool> in_use(cands.size(), false), failed(cands.size(), false);
  auto covered = [&](const Correspondence& c) {
    return std::all_of(c.q_of_p.begin(), c.q_of_p.end(), [](int q) { return q >= 0; });
  };
  double g = 0.0;
  int tried = 0;
  // Work of one global score: its ICD sums k⁴ table terms for k pairs.
  auto charge = [&](const Correspondence& c) {
    const double k = static_cast<double>(c.pairs().size());
    r.work += static_cast<long long>(std::min(1e15, k * k * k * k));
    if (r.work >= o.max_work) r.work_budget_hit = true;
  };
  for (size_t k = 0; k < ranked.size() && tried < o.max_iterations && !covered(cur) && !r.work_budget_hit; ++k) {
    const int id = ranked[k];
    Correspondence alt = cur;
    alt.add_path(cands[id], id);
    if (alt.pairs().size() == cur.pairs().size()) continue;  // nothing new under the 1-1 rule
    ++tried;
    charge(alt);
    const double g_alt = global_score(alt, vhat, v.median_icd, a, b, nullptr);
    if (g_alt >= g && allowed(alt)) {
      cur = alt;
      g = g_alt;
      in_use[id] = true;
    }
  }
  r.initial_paths = static_cast<int>(std::count(in_use.begin(), in_use.end(), true));
  // Supplant / attempt: the untried paths in rank order.
  size_t next = 0;
  for (; r.iterations < o.max_iterations && next < ranked.size() && !r.work_budget_hit; ++r.iterations) {
    if ((r.iterations & 7) == 0 && o.progress)
      o.progress("sa_iteration", o.max_iterations > 0 ? double(r.iterations) / o.max_iterations : 1.0);
    // Path contributing least.
    std::vector<double> contrib(cands.size(), 0.0);
    std::set<int> used;
    for (int p = 0; p < m; ++p)
      if (cur.source_path[p] >= 0) {
        contrib[cur.source_path[p]] += vhat(p, cur.q_of_p[p]);
        used.insert(cur.source_path[p]);
      }
    int weakest = -1;
    for (int id : used)
      if (weakest < 0 || contrib[id] < contrib[weakest]) weakest = id;
    // Attempt the next untried path in its place.
    while (next < ranked.size() && (in_use[ranked[next]] || failed[ranked[next]])) ++next;
    if (next >= ranked.size()) break;
    const int trial = ranked[next++];
    Correspondence alt = cur;
    if (weakest >= 0) alt.remove_path(weakest);
    alt.add_path(cands[trial], trial);
    // Refill holes left by the supplanted path from the other paths in use.
    for (int id : ranked)
      if (in_use[id] && id != weakest) alt.add_path(cands[id], id);
    charge(alt);
    const double g_alt = global_score(alt, vhat, v.median_icd, a, b, nullptr);
    if (g_alt > g && allowed(alt)) {
      cur = alt;
      g = g_alt;
      in_use[trial] = true;
      if (weakest >= 0) in_use[weakest] = false;
      ++r.accepted;
    } else {
      failed[trial] = true;
    }
  }
  r.global_score = global_score(cur, vhat, v.median_icd, a, b, &r.icd);
  r.matches = cur.pairs();
  finish(r, v.votes, o);
  return r;
}

SAResult greedy_selection(const VotingResult& v, const IntersectionConfiguration& a,
                          const IntersectionConfiguration& b, const SAOptions& o) {
  SAResult r;
  const int m = static_cast<int>(v.votes.rows()), n = static_cast<int>(v.votes.cols());
  std::vector<std::tuple<double, int, int>> all;
  for (int p = 0; p < m; ++p)
    for (int q = 0; q < n; ++q)
      if (v.votes(p, q) > 0) all.emplace_back(-v.votes(p, q), p, q);
  std::sort(all.begin(), all.end());
  std::vector<bool> up(m, false), uq(n, false);
  for (const auto& [neg, p, q] : all) {
    if (up[p] || uq[q]) continue;
    up[p] = uq[q] = true;
    r.matches.push_back({p, q});
  }
  std::sort(r.matches.begin(), r.matches.end());
  r.icd = r.matches.size() >= 2 ? icd_normalized(a, b, r.matches) : 0.0;
  finish(r, v.votes, o);
  return r;
}

}  // namespace symcorr
