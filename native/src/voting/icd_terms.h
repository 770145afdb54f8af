#pragma once
// Internals of the ICD sums shared by intersection_configuration.cpp and incremental_icd.cpp:
// input checks, the list of position pairs of a correspondence with their packed-table row
// bases, and the row sums over it (the inner loops of every ICD evaluation).
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/voting/intersection_configuration.h"

namespace symcorr::icd_detail {

constexpr int kMaxStackMatches = 64;  // ICD calls up to this size do not allocate
constexpr int kMaxStackPairs = kMaxStackMatches * (kMaxStackMatches + 1) / 2;


inline void check_compatible(const IntersectionConfiguration& s, const IntersectionConfiguration& t) {
  const ICOptions& a = s.options();
  const ICOptions& b = t.options();
  if (a.sigma_ratio != b.sigma_ratio || a.p != b.p || a.include_degenerate != b.include_degenerate)
    throw InvalidInputError(
        "intersection configuration: source and target tables were built with different sigma_ratio, p or "
        "include_degenerate");
}

inline void check_match(const IntersectionConfiguration& s, const IntersectionConfiguration& t, std::pair<int, int> mt) {
  if (mt.first < 0 || mt.first >= s.size() || mt.second < 0 || mt.second >= t.size()) {
    std::ostringstream os;
    os << "match (" << mt.first << ", " << mt.second << ") out of range (" << s.size() << " source, "
       << t.size() << " target points)";
    throw InvalidInputError("intersection configuration: " + os.str());
  }
}

/// Pair list of the positions in `matches` (a ≤ b, a < b when !degenerate): source and target
/// pair ids, packed-row bases, and multiplicities (1 for a == b, 2 otherwise).
struct PairList {
  int n = 0;
  int* ps;
  int* pt;
  long long* rs;
  long long* rt;
  double* f;
};

inline long long row_base(int p) { return static_cast<long long>(p) * (p + 1) / 2; }

inline double term(const double* S, const double* T, const PairList& L, int u, int w) {
  const long long es = L.ps[w] <= L.ps[u] ? L.rs[u] + L.ps[w] : L.rs[w] + L.ps[u];
  const long long et = L.pt[w] <= L.pt[u] ? L.rt[u] + L.pt[w] : L.rt[w] + L.pt[u];
  return std::abs(S[es] - T[et]);
}

/// Σ_{w < u} f_w·|S(ps_u, ps_w) − T(pt_u, pt_w)| for any pair order. Four partial sums break
/// the floating-point add dependency chain (the loop is latency bound otherwise).
inline double row_sum(const double* S, const double* T, const PairList& L, int u) {
  double r0 = 0.0, r1 = 0.0, r2 = 0.0, r3 = 0.0;
  int w = 0;
  for (; w + 4 <= u; w += 4) {
    r0 += L.f[w] * term(S, T, L, u, w);
    r1 += L.f[w + 1] * term(S, T, L, u, w + 1);
    r2 += L.f[w + 2] * term(S, T, L, u, w + 2);
    r3 += L.f[w + 3] * term(S, T, L, u, w + 3);
  }
  for (; w < u; ++w) r0 += L.f[w] * term(S, T, L, u, w);
  return (r0 + r1) + (r2 + r3);
}

/// `row_sum` when the source pair ids are increasing along the list (ps_w < ps_u for w < u).
inline double row_sum_sorted(const double* S, const double* T, const PairList& L, int u) {
  const double* Su = S + L.rs[u];
  const int ptu = L.pt[u];
  const long long rtu = L.rt[u];
  auto t = [&](int w) {
    const int ptw = L.pt[w];
    const long long et = ptw <= ptu ? rtu + ptw : L.rt[w] + ptu;
    return L.f[w] * std::abs(Su[L.ps[w]] - T[et]);
  };
  double r0 = 0.0, r1 = 0.0, r2 = 0.0, r3 = 0.0;
  int w = 0;
  for (; w + 4 <= u; w += 4) {
    r0 += t(w);
    r1 += t(w + 1);
    r2 += t(w + 2);
    r3 += t(w + 3);
  }
  for (; w < u; ++w) r0 += t(w);
  return (r0 + r1) + (r2 + r3);
}

inline void push_pair(PairList& L, int si, int sj, int ti, int tj, double mult) {
  const int a = IntersectionConfiguration::pair_index(si, sj);
  const int b = IntersectionConfiguration::pair_index(ti, tj);
  L.ps[L.n] = a;
  L.pt[L.n] = b;
  L.rs[L.n] = row_base(a);
  L.rt[L.n] = row_base(b);
  L.f[L.n] = mult;
  ++L.n;
}

/// Storage for a PairList: on the stack up to kMaxStackPairs, else on the heap.
struct PairStorage {
  std::array<int, kMaxStackPairs> ps_s, pt_s;
  std::array<long long, kMaxStackPairs> rs_s, rt_s;
  std::array<double, kMaxStackPairs> f_s;
  std::vector<int> ps_h, pt_h;
  std::vector<long long> rs_h, rt_h;
  std::vector<double> f_h;
  PairList list(std::size_t capacity) {
    PairList L;
    if (capacity <= static_cast<std::size_t>(kMaxStackPairs)) {
      L.ps = ps_s.data();
      L.pt = pt_s.data();
      L.rs = rs_s.data();
      L.rt = rt_s.data();
      L.f = f_s.data();
    } else {
      ps_h.resize(capacity);
      pt_h.resize(capacity);
      rs_h.resize(capacity);
      rt_h.resize(capacity);
      f_h.resize(capacity);
      L.ps = ps_h.data();
      L.pt = pt_h.data();
      L.rs = rs_h.data();
      L.rt = rt_h.data();
      L.f = f_h.data();
    }
    return L;
  }
};

/// Pairs (a, b), b ≤ a (b < a without degenerate terms), of the positions of `mt[0..n)`, in
/// the order a outer, b inner. When `mt` is sorted by source index the source pair ids then
/// come out non-decreasing.
inline void build_pairs(const std::pair<int, int>* mt, int n, bool degenerate, PairList& L) {
  for (int a = 0; a < n; ++a) {
    const int bend = degenerate ? a + 1 : a;
    for (int b = 0; b < bend; ++b)
      push_pair(L, mt[a].first, mt[b].first, mt[a].second, mt[b].second, a == b ? 1.0 : 2.0);
  }
}


}  // namespace symcorr::icd_detail
