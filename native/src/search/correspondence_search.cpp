#include "symcorr/search/correspondence_search.h"

#include "symcorr/core/exceptions.h"
#include "symcorr/core/option_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <queue>

#include "pruning_tests.h"
#include "symcorr/search/side_consistency.h"
#include "symcorr/voting/incremental_icd.h"

namespace symcorr {

const char* prune_test_name(PruneTest t) {
  static const char* names[] = {"kind",     "centricity", "trunk_distance", "path_length", "path_radius",
                                "topology", "symmetry",   "spatial",        "orientation", "bound",
                                "icd_bound"};
  const int i = static_cast<int>(t);
  return i >= 0 && i < kPruneTestCount ? names[i] : "?";
}

std::vector<int> search_order(const PreparedShape& P, MatchMode mode) {
  const int F = P.n_features();
  std::vector<int> order(F);
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> part_size(std::max(1, P.structure.n_parts), 0);
  for (int f = 0; f < F; ++f) ++part_size[P.part[f]];
  auto junction = [&](int f) { return P.features[f].kind == NodeKind::End ? 1 : 0; };
  if (mode == MatchMode::Electors) {
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      if (junction(a) != junction(b)) return junction(a) < junction(b);
      return P.centricity[a] < P.centricity[b];
    });
  } else {
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const int pa = P.part[a], pb = P.part[b];
      if (pa != pb) return part_size[pa] != part_size[pb] ? part_size[pa] > part_size[pb] : pa < pb;
      if (junction(a) != junction(b)) return junction(a) < junction(b);
      return P.centricity[a] < P.centricity[b];
    });
  }
  return order;
}

namespace {

struct Searcher {
  detail::SearchContext ctx;
  SearchResult res;
  long long test_work = 0;  // pair-test work units (SearchOptions::max_work); ICD terms come on top
  std::vector<int> order;
  int best = 0;
  // Max-heap on ICD keeps the best `max_candidates` leaves.
  std::priority_queue<std::pair<double, int>> heap;
  std::vector<Candidate> store;
  // Raw ICDs of the prefixes of `ctx.matched`: a push at position k truncates it to k, so its
  // first min(size, |matched|) entries always belong to the current path.
  std::unique_ptr<IncrementalIcd> path_icd;

  Searcher(const PreparedShape& P, const PreparedShape& Q, const SearchOptions& o) : ctx{P, Q, o, {}, {}, {}, {}, {}} {
    ctx.match_of_p.assign(P.n_features(), -1);
    ctx.match_of_q.assign(Q.n_features(), -1);
    ctx.emb_p = detail::normalized_embedding(P);
    ctx.emb_q = detail::normalized_embedding(Q);
    ctx.path_length_p_t = P.path_length.transpose();
    ctx.path_length_q_t = Q.path_length.transpose();
    ctx.path_radius_p_t = P.path_radius.transpose();
    ctx.path_radius_q_t = Q.path_radius.transpose();
    // The tests that look at (p, q) alone are evaluated once per pair, not at every tree node.
    n_q = Q.n_features();
    static_failure.assign(static_cast<size_t>(P.n_features()) * n_q, -1);
    for (int p = 0; p < P.n_features(); ++p)
      for (int q = 0; q < n_q; ++q) static_failure[static_cast<size_t>(p) * n_q + q] = first_static_failure(p, q);
    if (P.ic && Q.ic) path_icd = std::make_unique<IncrementalIcd>(*P.ic, *Q.ic);
    if (n_q <= 64) {
      static_targets.assign(P.n_features(), 0);
      for (int p = 0; p < P.n_features(); ++p)
        for (int q = 0; q < n_q; ++q)
          if (static_failure[static_cast<size_t>(p) * n_q + q] < 0) static_targets[p] |= std::uint64_t{1} << q;
    }
  }

  int n_q = 0;
  std::vector<signed char> static_failure;  // #F_P × #F_Q first failing pair-local test, or -1
  // Per source feature, the targets its pair-local tests accept (bit q); empty when #F_Q > 64.
  std::vector<std::uint64_t> static_targets;
  std::uint64_t used_q = 0;  // targets on the current path (bit q), with static_targets

  // Upper bound on the matches of any leaf below a node at `next_level` with the current path:
  // each remaining source feature adds at most one, and only if one of the targets its
  // pair-local tests accept is still free.
  int reachable_matches(int next_level) const {
    const int k = static_cast<int>(ctx.matched.size());
    const int m = static_cast<int>(order.size());
    if (static_targets.empty()) return k + std::min(m - next_level, n_q - k);
    int more = 0;
    for (int l = next_level; l < m; ++l) more += (static_targets[order[l]] & ~used_q) != 0;
    return k + std::min(more, n_q - k);
  }

  // Branch and bound on the number of matches: no leaf below can come within `null_slack` of
  // the longest leaf found so far. Such leaves would be cut at their last "nothing" branch
  // anyway; the bound cuts them where it first knows.
  bool match_bound_cuts(int reachable) const {
    return enabled(PruneTest::Bound) && reachable < best - ctx.opt.null_slack;
  }

  bool enabled(PruneTest t) const { return ctx.opt.enabled[static_cast<int>(t)]; }
  std::uint64_t bit(int q) const { return static_targets.empty() ? 0 : std::uint64_t{1} << q; }

  bool passes(int p, int q) {
    const long long k = static_cast<long long>(ctx.matched.size());
    test_work += 1 + k * (k + 1) / 2;
    const int t = first_failure(p, q);
    if (t >= 0) ++res.stats.pruned[t];
    return t < 0;
  }

  // The first of the pair-local tests (kind, centricity, trunk distance) that rejects (p, q), or -1.
  int first_static_failure(int p, int q) const {
    using T = PruneTest;
    const bool thesis = ctx.opt.mode == MatchMode::Thesis;
    auto fail = [](T t) { return static_cast<int>(t); };
    if (ctx.opt.match_kinds && enabled(T::Kind) && !detail::test_kind(ctx, p, q)) return fail(T::Kind);
    if (enabled(T::Centricity) && !detail::test_centricity(ctx, p, q)) return fail(T::Centricity);
    if (thesis && enabled(T::TrunkDistance) && !detail::test_trunk_distance(ctx, p, q)) return fail(T::TrunkDistance);
    return -1;
  }

  // The first pruning test that rejects (p, q) as the next pair, or -1 (tests in PruneTest order).
  int first_failure(int p, int q) const {
    using T = PruneTest;
    const bool thesis = ctx.opt.mode == MatchMode::Thesis;
    auto fail = [](T t) { return static_cast<int>(t); };
    const int local = static_failure[static_cast<size_t>(p) * n_q + q];
    if (local >= 0) return local;
    if (enabled(T::PathLength) && !detail::test_path_length(ctx, p, q)) return fail(T::PathLength);
    if (enabled(T::PathRadius) && !detail::test_path_radius(ctx, p, q)) return fail(T::PathRadius);
    if (enabled(T::Topology) && !detail::test_topology(ctx, p, q)) return fail(T::Topology);
    if (thesis && enabled(T::Symmetry) && !detail::test_symmetry(ctx, p, q)) return fail(T::Symmetry);
    if (enabled(T::Spatial) && !detail::test_spatial(ctx, p, q)) return fail(T::Spatial);
    if (thesis && enabled(T::Orientation) && !detail::test_orientation(ctx, p, q)) return fail(T::Orientation);
    return -1;
  }

  // Normalized ICD of the current path.
  double leaf_icd() {
    const size_t n = ctx.matched.size();
    const double terms = quadruples(n);
    return terms > 0 ? raw_prefix_icd() / terms : 0.0;
  }

  // Raw ICD of the current path from the cached ICDs of its prefixes: sibling leaves share them,
  // and each prefix's increment (the terms with its last pair) is computed at most once.
  double raw_prefix_icd() {
    if (!path_icd) return 0.0;  // no tables (a shape without features never reaches a leaf)
    const size_t n = ctx.matched.size();
    // After "nothing" branches the path may still hold pairs of a deeper, finished branch.
    path_icd->truncate(n);
    for (size_t i = path_icd->size(); i < n; ++i) path_icd->push(ctx.matched[i]);
    res.stats.icd_terms = path_icd->terms();
    return path_icd->raw();
  }

  // Number of ICD terms of a path with n pairs (the normalization of the ICD).
  double quadruples(size_t n) const {
    const double per_side = ctx.P.ic->options().include_degenerate ? double(n) * n : double(n) * (n - 1.0);
    return per_side * per_side;
  }

  // Branch and bound on the ICD, once the candidate store is full: every leaf below the current
  // path holds its pairs, so its raw ICD is at least the path's (the terms are non-negative), and
  // it has at most `reachable_matches` pairs, so its normalized ICD is at least raw / quadruples(that).
  // When that bound is not below the worst kept ICD no leaf below can enter the store.
  bool icd_bound_cuts(int reachable) {
    if (!enabled(PruneTest::IcdBound) || heap.empty() ||
        static_cast<int>(store.size()) < ctx.opt.max_candidates)
      return false;
    const double terms = quadruples(static_cast<size_t>(reachable));
    if (!(terms > 0)) return false;
    return raw_prefix_icd() / terms >= heap.top().first;
  }

  void leaf() {
    ++res.stats.leaves;
    const int k = static_cast<int>(ctx.matched.size());
    if (k < ctx.opt.min_matches) return;
    best = std::max(best, k);
    if (k < ctx.opt.min_leaf_ratio * best) return;  // too short to ever vote: skip its ICD
    const bool full = static_cast<int>(store.size()) >= ctx.opt.max_candidates;
    const double icd = leaf_icd();
    if (!full) {
      heap.push({icd, static_cast<int>(store.size())});
      store.push_back(Candidate{ctx.matched, icd});
    } else if (!heap.empty() && icd < heap.top().first) {
      const int slot = heap.top().second;
      heap.pop();
      store[slot] = Candidate{ctx.matched, icd};
      heap.push({icd, slot});
    }
  }

  void dfs(int level) {
    if (res.stats.visited >= ctx.opt.max_tree_nodes) {
      res.stats.budget_hit = true;
      return;
    }
    res.stats.work = test_work + res.stats.icd_terms;
    if (res.stats.work >= ctx.opt.max_work) {
      res.stats.budget_hit = res.stats.work_budget_hit = true;
      return;
    }
    if ((res.stats.visited & 4095) == 0 && ctx.opt.progress)
      ctx.opt.progress("search", std::min(1.0, std::max(double(res.stats.visited) / ctx.opt.max_tree_nodes,
                                                       double(res.stats.work) / ctx.opt.max_work)));
    ++res.stats.visited;
    const int m = static_cast<int>(order.size());
    if (level == m) {
      leaf();
      return;
    }
    const int p = order[level];
    for (int q = 0; q < ctx.Q.n_features(); ++q) {
      if (ctx.match_of_q[q] >= 0) continue;
      if (!passes(p, q)) continue;
      ctx.match_of_p[p] = q;
      ctx.match_of_q[q] = p;
      used_q ^= bit(q);
      if (path_icd) path_icd->truncate(ctx.matched.size());
      ctx.matched.push_back({p, q});
      std::vector<char> decided_before = std::move(ctx.decided);
      ctx.decided = decided_sides(ctx.P, ctx.Q, ctx.matched);
      const int reachable = reachable_matches(level + 1);
      if (match_bound_cuts(reachable))
        ++res.stats.pruned[static_cast<int>(PruneTest::Bound)];
      else if (icd_bound_cuts(reachable))
        ++res.stats.pruned[static_cast<int>(PruneTest::IcdBound)];
      else
        dfs(level + 1);
      ctx.matched.pop_back();
      ctx.decided = std::move(decided_before);
      used_q ^= bit(q);
      ctx.match_of_p[p] = -1;
      ctx.match_of_q[q] = -1;
      if (res.stats.budget_hit) return;
    }
    // Match p to nothing.
    if (!ctx.opt.partial) return;
    if (match_bound_cuts(reachable_matches(level + 1))) {
      ++res.stats.pruned[static_cast<int>(PruneTest::Bound)];
      return;
    }
    dfs(level + 1);
  }
};

}  // namespace

std::vector<PairVerdict> explain_correspondence(const PreparedShape& P, const PreparedShape& Q,
                                                const std::vector<std::pair<int, int>>& pairs,
                                                const SearchOptions& o) {
  Searcher s(P, Q, o);
  const std::vector<int> order = search_order(P, o.mode);
  std::vector<int> level_of(P.n_features(), -1), target_of(P.n_features(), -1);
  for (size_t k = 0; k < order.size(); ++k) level_of[order[k]] = static_cast<int>(k);
  std::vector<bool> q_used(Q.n_features(), false);
  for (const auto& [p, q] : pairs) {
    if (p < 0 || p >= P.n_features() || q < 0 || q >= Q.n_features())
      throw InvalidInputError("pair " + std::to_string(p) + ":" + std::to_string(q) + " is out of range: the source has " +
                              std::to_string(P.n_features()) + " feature nodes, the target " +
                              std::to_string(Q.n_features()));
    if (target_of[p] >= 0 || q_used[q])
      throw InvalidInputError("pair " + std::to_string(p) + ":" + std::to_string(q) +
                              " repeats a feature node (a correspondence is one-to-one)");
    target_of[p] = q;
    q_used[q] = true;
  }
  std::vector<PairVerdict> out;
  for (int p : order) {
    const int q = target_of[p];
    if (q < 0) continue;
    out.push_back({p, q, level_of[p], s.first_failure(p, q)});
    s.ctx.match_of_p[p] = q;
    s.ctx.match_of_q[q] = p;
    s.ctx.matched.push_back({p, q});
    s.ctx.decided = decided_sides(P, Q, s.ctx.matched);
  }
  return out;
}

void validate_options(const SearchOptions& o) {
  const std::pair<const char*, double> tolerances[] = {
      {"part_share_tolerance", o.part_share_tolerance},
      {"centricity_tolerance", o.centricity_tolerance},
      {"trunk_tolerance", o.trunk_tolerance},
      {"trunk_core_share_tolerance", o.trunk_core_share_tolerance},
      {"path_length_tolerance", o.path_length_tolerance},
      {"path_radius_tolerance", o.path_radius_tolerance},
      {"rotation_distortion_tolerance", o.rotation_distortion_tolerance},
      {"spatial_flat_volume", o.spatial_flat_volume},
      {"spatial_max_stress", o.spatial_max_stress}};
  for (const auto& [name, x] : tolerances) check_option(name, x, 0, 1e6);
  check_option("orientation_confidence", o.orientation_confidence, 0, 1);
  check_option("spatial_references", o.spatial_references, 0, 1000);
  check_option("max_tree_nodes", static_cast<double>(o.max_tree_nodes), 1, 1e12);
  check_option("max_work", static_cast<double>(o.max_work), 1, 1e15);
  check_option("max_candidates", o.max_candidates, 1, 1e7);
  check_option("null_slack", o.null_slack, 0, 1000);
  check_option("min_matches", o.min_matches, 0, 1000);
  check_option("min_leaf_ratio", o.min_leaf_ratio, 0, 1);
}

SearchResult correspondence_search(const PreparedShape& P, const PreparedShape& Q, const SearchOptions& o) {
  validate_options(o);
  Searcher s(P, Q, o);
  s.order = search_order(P, o.mode);
  s.res.order = s.order;
  if (P.n_features() > 0 && Q.n_features() > 0) s.dfs(0);
  s.res.stats.best_matches = s.best;
  s.res.candidates = std::move(s.store);
  std::stable_sort(s.res.candidates.begin(), s.res.candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.icd < b.icd; });
  return s.res;
}

}  // namespace symcorr
