#include "symcorr/search/side_consistency.h"

#include <cmath>

#include "symcorr/features/limb_bend.h"

namespace symcorr {
namespace {

double bend_of(const PreparedShape& s, int f) {
  return f >= 0 && f < static_cast<int>(s.limb_bend.size()) ? s.limb_bend[f] : 0.0;
}
bool bends_decide(const PreparedShape& P, const PreparedShape& Q, int p, int q) {
  return std::abs(bend_of(P, p)) >= kLimbBendMinChirality && std::abs(bend_of(Q, q)) >= kLimbBendMinChirality;
}

}  // namespace

std::vector<char> decided_sides(const PreparedShape& P, const PreparedShape& Q,
                                const std::vector<std::pair<int, int>>& m) {
  const size_t k = m.size();
  std::vector<char> d(k, 0);
  for (size_t i = 0; i < k; ++i) d[i] = bends_decide(P, Q, m[i].first, m[i].second);
  for (bool grew = true; grew;) {
    grew = false;
    for (size_t i = 0; i < k; ++i) {
      if (d[i]) continue;
      for (size_t j = 0; j < k && !d[i]; ++j)
        if (d[j] && P.side(m[i].first, m[j].first) != 0 && Q.side(m[i].second, m[j].second) != 0) d[i] = grew = true;
    }
  }
  return d;
}

SideEvidence side_evidence(const PreparedShape& P, const PreparedShape& Q, int p, int q,
                           const std::vector<std::pair<int, int>>& matched, const std::vector<char>& decided) {
  SideEvidence e;
  e.bends_decide = bends_decide(P, Q, p, q);
  e.bends_agree = !e.bends_decide || (bend_of(P, p) > 0) == (bend_of(Q, q) > 0);
  for (size_t i = 0; i < matched.size(); ++i) {
    const auto [pi, qi] = matched[i];
    if ((pi == p && qi == q) || !(e.bends_decide || (i < decided.size() && decided[i]))) continue;
    const int a = P.side(p, pi), b = Q.side(q, qi);
    if (a == 0 || b == 0) continue;
    (a == b ? e.same : e.opposite)++;
  }
  return e;
}

bool sides_consistent(const PreparedShape& P, const PreparedShape& Q, const std::vector<std::pair<int, int>>& pairs) {
  const std::vector<char> decided = decided_sides(P, Q, pairs);
  for (const auto& [p, q] : pairs)
    if (!side_evidence(P, Q, p, q, pairs, decided).consistent()) return false;
  return true;
}

}  // namespace symcorr
