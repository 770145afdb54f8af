#include "symcorr/symmetry/symmetry_detector.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <set>

#include "symcorr/core/disjoint_sets.h"

namespace symcorr {
namespace {

double rel_diff(double a, double b, double floor) {
  return std::abs(a - b) / std::max(0.5 * (a + b), floor);
}

// Link oriented so that it starts at `junction`.
SkeletonLink oriented(const SkeletonLink& l, int junction) { return l.from == junction ? l : reversed_link(l); }

// Radius along a link, smoothed over a window of +-2 nodes (node radii are noisy).
std::vector<double> smoothed_radius(const Skeleton& s, const SkeletonLink& l) {
  const int m = static_cast<int>(l.nodes.size());
  std::vector<double> r(m);
  for (int i = 0; i < m; ++i) {
    double sum = 0;
    int c = 0;
    for (int k = std::max(1, i - 2); k <= std::min(m - 1, i + 2); ++k) {
      sum += s.radius[l.nodes[k]];
      ++c;
    }
    r[i] = c ? sum / c : s.radius[l.nodes[i]];
  }
  return r;
}

// Covered fraction of link x by the continuous run of symmetric nodes starting at the junction.
// Nodes inside the junction's own ball (arc < junction radius) are not tested: their radii
// describe the branching region, not the branch.
double coverage(const Skeleton& s, const SkeletonLink& x, const SkeletonLink& y, double junction_radius,
                const SymmetryOptions& o) {
  if (x.nodes.size() < 2 || y.nodes.size() < 2) return 0.0;
  const std::vector<double> rx = smoothed_radius(s, x), ry = smoothed_radius(s, y);
  const double longest = std::max(x.length, y.length);
  const double max_gap = o.locality_gap_ratio * longest;
  double covered = 0.0, gap_start = -1.0;
  size_t jb = 1;
  for (size_t i = 1; i < x.nodes.size(); ++i) {
    const double ta = x.arc[i];
    while (jb + 1 < y.nodes.size() && std::abs(y.arc[jb + 1] - ta) <= std::abs(y.arc[jb] - ta)) ++jb;
    const double tb = y.arc[jb];
    if (ta <= junction_radius && tb <= junction_radius * (1 + o.distance_tolerance)) {
      covered = ta;
      continue;
    }
    const bool similar = rel_diff(rx[i], ry[jb], 1e-12) <= o.similarity_tolerance;
    const bool distant = rel_diff(ta, tb, junction_radius) <= o.distance_tolerance;
    const bool beyond = ta > y.length + o.distance_tolerance * std::max(y.length, junction_radius);
    if (similar && distant && !beyond) {
      gap_start = -1.0;
      covered = ta;
    } else {
      if (gap_start < 0) gap_start = covered;
      if (ta - gap_start > max_gap) break;
    }
  }
  return covered / longest;
}

}  // namespace

SymmetryInfo detect_symmetry(const Skeleton& skel, const std::vector<bool>& is_feature, const SymmetryOptions& o) {
  SymmetryInfo info;
  const int n = skel.n_nodes();
  info.links = skeleton_links(skel, is_feature);
  info.node_score = Eigen::VectorXd::Zero(n);
  info.link_score.assign(info.links.size(), 0.0);
  info.partner.assign(n, -1);
  info.symmetry_core.assign(n, -1);
  info.group_of.assign(n, -1);
  const auto deg = skeleton_branch_degrees(skel);

  // Links incident to each junction.
  std::vector<std::vector<int>> at(n);
  for (size_t l = 0; l < info.links.size(); ++l) {
    const auto& L = info.links[l];
    if (!L.central() && L.nodes.size() > 2) continue;  // loop on a single junction: not comparable
    at[L.from].push_back(static_cast<int>(l));
    if (L.to != L.from) at[L.to].push_back(static_cast<int>(l));
  }

  // Extend a link that stops at a junction while the other one goes on: follow the
  // straightest continuation (a glued-on part creates a junction on one side only).
  auto extend = [&](SkeletonLink x, double other_length, int j) {
    for (int step = 0; step < 2 && x.length < other_length * (1.0 - o.distance_tolerance) && x.to != j &&
                       deg[x.to] >= 3 && x.nodes.size() >= 2;
         ++step) {
      const Eigen::RowVector3d dir =
          (skel.positions.row(x.to) - skel.positions.row(x.nodes[x.nodes.size() - 2])).normalized();
      int best = -1;
      double best_cos = -2.0;
      SkeletonLink best_link;
      for (int l : at[x.to]) {
        SkeletonLink c = oriented(info.links[l], x.to);
        if (c.nodes.size() < 2 || c.nodes[1] == x.nodes[x.nodes.size() - 2]) continue;
        if (std::find(c.nodes.begin(), c.nodes.end(), j) != c.nodes.end()) continue;
        const int k = std::min<int>(2, static_cast<int>(c.nodes.size()) - 1);
        const Eigen::RowVector3d d = (skel.positions.row(c.nodes[k]) - skel.positions.row(x.to)).normalized();
        if (dir.dot(d) > best_cos) {
          best_cos = dir.dot(d);
          best = l;
          best_link = c;
        }
      }
      if (best < 0) break;
      const double base = x.length;
      for (size_t i = 1; i < best_link.nodes.size(); ++i) {
        x.nodes.push_back(best_link.nodes[i]);
        x.arc.push_back(base + best_link.arc[i]);
      }
      x.edges.insert(x.edges.end(), best_link.edges.begin(), best_link.edges.end());
      x.to = best_link.to;
      x.length = x.arc.back();
    }
    return x;
  };

  // 1. Junction-span voting.
  auto pair_score = [&](int j, int la, int lb, int* end_a = nullptr, int* end_b = nullptr) {
    SkeletonLink x = oriented(info.links[la], j), y = oriented(info.links[lb], j);
    x = extend(x, y.length, j);
    y = extend(y, x.length, j);
    if (end_a) *end_a = x.to;
    if (end_b) *end_b = y.to;
    const double floor = skel.radius[j] > 0 ? skel.radius[j] : 1e-12;
    return std::min(coverage(skel, x, y, floor, o), coverage(skel, y, x, floor, o));
  };
  std::vector<std::vector<SymmetricLinkPair>> pairs_at(n);
  for (int j = 0; j < n; ++j) {
    if (deg[j] < 3) continue;
    const auto& L = at[j];
    for (size_t a = 0; a < L.size(); ++a)
      for (size_t b = a + 1; b < L.size(); ++b) {
        int ea = -1, eb = -1;
        const double sc = pair_score(j, L[a], L[b], &ea, &eb);
        if (sc >= o.pair_threshold) pairs_at[j].push_back({j, L[a], L[b], sc, ea, eb});
      }
  }
  for (int j = 0; j < n; ++j) {
    if (deg[j] < 3) continue;
    const auto& L = at[j];
    std::set<int> paired;
    for (const auto& p : pairs_at[j]) {
      paired.insert(p.link_a);
      paired.insert(p.link_b);
    }
    for (const auto& p : pairs_at[j])
      for (int z : L) {
        if (paired.count(z)) continue;
        info.link_score[z] += p.score;
        for (int node : info.links[z].nodes)
          if (node != j) info.node_score[node] += p.score;
      }
    info.link_pairs.insert(info.link_pairs.end(), pairs_at[j].begin(), pairs_at[j].end());
  }

  // 2. Symmetry axes from central links. A link of the strongest symmetric pair at a junction (an
  // arm, paired with the other arm at the shoulders) lies on one side of that symmetry: it may
  // collect votes at its other end (the fingers of a hand vote for the arm) but is not an axis.
  // Weaker pairs at a junction with a stronger one (the neck and the spine of a quadruped next to
  // its front legs) do not count here.
  std::vector<bool> paired_link(info.links.size(), false);
  for (int j = 0; j < n; ++j) {
    const SymmetricLinkPair* top = nullptr;
    for (const auto& p : pairs_at[j])
      if (!top || p.score > top->score) top = &p;
    if (top) paired_link[top->link_a] = paired_link[top->link_b] = true;
  }
  std::vector<int> central;
  for (size_t l = 0; l < info.links.size(); ++l) {
    const auto& L = info.links[l];
    if (o.axes_avoid_paired_links && paired_link[l]) continue;
    if (L.central() && deg[L.from] >= 3 && deg[L.to] >= 3 && info.link_score[l] >= o.axis_threshold)
      central.push_back(static_cast<int>(l));
  }
  std::stable_sort(central.begin(), central.end(),
                   [&](int a, int b) { return info.link_score[a] > info.link_score[b]; });
  std::vector<int> axis_degree(n, 0);
  DisjointSets joined(n);
  std::vector<int> accepted;
  for (int l : central) {
    const auto& L = info.links[l];
    if (axis_degree[L.from] >= 2 || axis_degree[L.to] >= 2) continue;  // would branch
    if (!joined.unite(L.from, L.to)) continue;                           // would close a cycle
    ++axis_degree[L.from];
    ++axis_degree[L.to];
    accepted.push_back(l);
  }
  // Chain accepted links into node sequences.
  std::vector<bool> link_used(info.links.size(), false);
  for (int start = 0; start < n; ++start) {
    if (axis_degree[start] != 1) continue;
    std::vector<int> path = {start};
    int cur = start;
    bool extended = true;
    while (extended) {
      extended = false;
      for (int l : accepted) {
        if (link_used[l]) continue;
        const auto& L = info.links[l];
        if (L.from != cur && L.to != cur) continue;
        const SkeletonLink ol = oriented(L, cur);
        path.insert(path.end(), ol.nodes.begin() + 1, ol.nodes.end());
        link_used[l] = true;
        cur = ol.to;
        extended = true;
        break;
      }
    }
    if (path.size() > 1) info.axes.push_back(path);
  }
  std::vector<bool> on_axis(n, false);
  for (const auto& a : info.axes)
    for (int v : a) on_axis[v] = true;
  // Junctions on (or at the far end of) a symmetric link of another junction: the hand at the end
  // of an arm. Their own symmetric links (the fingers) are paired by the recursion below.
  std::vector<bool> on_symmetric_link(n, false);
  for (const auto& p : info.link_pairs)
    for (int l : {p.link_a, p.link_b})
      for (int v : info.links[l].nodes)
        if (v != p.junction) on_symmetric_link[v] = true;
  for (int j = 0; j < n; ++j)
    if (!pairs_at[j].empty() && !on_axis[j] && deg[j] >= 3 && !on_symmetric_link[j]) {
      // Single-node axis (a star), unless the junction sits on a symmetric link of another junction.
      info.axes.push_back({j});
      on_axis[j] = true;
    }

  // 3./4. Symmetry pairs and groups at core nodes, with recursion below junction pairs.
  std::function<void(int, const std::vector<SymmetricLinkPair>&, int, int)> assign;
  assign = [&](int core, const std::vector<SymmetricLinkPair>& cand, int j, int depth) {
    // Groups: connected sets of >= 3 links in the "is symmetric to" graph where
    // every member has at least two partners (octopus legs), not a chain of pairs.
    // A link takes part when it has two partners scoring within `group_score_margin` of the
    // junction's best pair, or three partners at all: a tail that looks a little like both legs
    // does not make the legs a group, an odd leg among eight does not leave the octopus's.
    double best_score = 0.0;
    for (const auto& p : cand) best_score = std::max(best_score, p.score);
    std::map<int, int> strong, total;
    for (const auto& p : cand)
      for (int l : {p.link_a, p.link_b}) {
        ++total[l];
        if (p.score >= best_score - o.group_score_margin) ++strong[l];
      }
    auto member = [&](int l) { return strong[l] >= 2 || total[l] >= 3; };
    std::map<int, std::set<int>> nb;
    for (const auto& p : cand) {
      if (!member(p.link_a) || !member(p.link_b)) continue;
      nb[p.link_a].insert(p.link_b);
      nb[p.link_b].insert(p.link_a);
    }
    std::set<int> in_group, seen;
    for (const auto& [l, partners] : nb) {
      if (seen.count(l)) continue;
      std::vector<int> comp, stack = {l};
      seen.insert(l);
      while (!stack.empty()) {
        const int x = stack.back();
        stack.pop_back();
        comp.push_back(x);
        for (int y : nb[x])
          if (!seen.count(y)) {
            seen.insert(y);
            stack.push_back(y);
          }
      }
      if (comp.size() < 3) continue;
      const bool dense = std::all_of(comp.begin(), comp.end(), [&](int x) { return nb[x].size() >= 2; });
      if (!dense) continue;
      std::sort(comp.begin(), comp.end());
      std::vector<int> nodes;
      for (int g : comp) {
        in_group.insert(g);
        nodes.push_back(oriented(info.links[g], j).to);
      }
      const int gid = static_cast<int>(info.groups.size());
      for (int v : nodes) {
        info.group_of[v] = gid;
        info.symmetry_core[v] = core;
      }
      info.groups.push_back(nodes);
    }
    std::vector<SymmetricLinkPair> sorted = cand;
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const SymmetricLinkPair& a, const SymmetricLinkPair& b) { return a.score > b.score; });
    std::set<int> taken = in_group;
    for (const auto& p : sorted) {
      if (taken.count(p.link_a) || taken.count(p.link_b)) continue;
      taken.insert(p.link_a);
      taken.insert(p.link_b);
      const int fa = p.end_a >= 0 ? p.end_a : oriented(info.links[p.link_a], j).to;
      const int fb = p.end_b >= 0 ? p.end_b : oriented(info.links[p.link_b], j).to;
      if (fa == fb || info.partner[fa] >= 0 || info.partner[fb] >= 0) continue;
      info.pairs.push_back({std::min(fa, fb), std::max(fa, fb)});
      info.partner[fa] = fb;
      info.partner[fb] = fa;
      info.symmetry_core[fa] = info.symmetry_core[fb] = core;
      // Recurse: pair the outgoing links of two symmetric junctions.
      if (depth < o.max_recursion && deg[fa] >= 3 && deg[fb] >= 3) {
        std::vector<SymmetricLinkPair> sub;
        for (int la : at[fa]) {
          if (la == p.link_a) continue;
          for (int lb : at[fb]) {
            if (lb == p.link_b) continue;
            const SkeletonLink x = oriented(info.links[la], fa), y = oriented(info.links[lb], fb);
            const double fl = std::max(skel.radius[fa], 1e-12);
            const double sc = std::min(coverage(skel, x, y, fl, o), coverage(skel, y, x, fl, o));
            if (sc >= o.pair_threshold) sub.push_back({fa, la, lb, sc});
          }
        }
        // Pair by score, one partner per link, far ends map across the two junctions.
        std::stable_sort(sub.begin(), sub.end(),
                         [](const SymmetricLinkPair& a, const SymmetricLinkPair& b) { return a.score > b.score; });
        std::set<int> ta, tb;
        for (const auto& q : sub) {
          if (ta.count(q.link_a) || tb.count(q.link_b)) continue;
          ta.insert(q.link_a);
          tb.insert(q.link_b);
          const int ga = oriented(info.links[q.link_a], fa).to, gb = oriented(info.links[q.link_b], fb).to;
          if (ga == gb || info.partner[ga] >= 0 || info.partner[gb] >= 0) continue;
          info.pairs.push_back({std::min(ga, gb), std::max(ga, gb)});
          info.partner[ga] = gb;
          info.partner[gb] = ga;
          info.symmetry_core[ga] = info.symmetry_core[gb] = core;
        }
      }
    }
  };
  for (int j = 0; j < n; ++j)
    if (on_axis[j] && deg[j] >= 3) assign(j, pairs_at[j], j, 0);
  std::sort(info.pairs.begin(), info.pairs.end());
  info.symmetry_found = !info.axes.empty() || !info.groups.empty();
  return info;
}

}  // namespace symcorr
