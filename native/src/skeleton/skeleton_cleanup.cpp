#include "symcorr/skeleton/skeleton_cleanup.h"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <set>

namespace symcorr {
namespace {

// Mutable graph view used during clean-up.
struct WorkGraph {
  std::vector<Eigen::Vector3d> pos;
  std::vector<double> weight;          // number of surface vertices (>= 1 for weighting)
  std::vector<std::set<int>> adj;
  std::set<std::pair<int, int>> joint; // joint edges (a < b)
  std::vector<int> redirect;           // node -> node it was merged into (self when alive)
  std::vector<bool> alive;

  int find(int x) {
    while (redirect[x] != x) x = redirect[x] = redirect[redirect[x]];
    return x;
  }
  bool is_joint(int a, int b) const { return joint.count({std::min(a, b), std::max(a, b)}) > 0; }

  // Walk from `start` through `first` along degree-2 nodes. `interior` gets the
  // degree-2 nodes passed, `end` the first node of another degree; `ok` is false
  // when the walk meets a joint edge.
  struct Chain {
    std::vector<int> interior;
    int end = -1;
    double length = 0.0;
    bool ok = true;
  };
  Chain walk(int start, int first) const {
    Chain c;
    if (is_joint(start, first)) {
      c.ok = false;
      return c;
    }
    int prev = start, cur = first;
    c.length = (pos[start] - pos[cur]).norm();
    while (degree(cur) == 2) {
      c.interior.push_back(cur);
      int next = -1;
      for (int x : adj[cur])
        if (x != prev) next = x;
      if (next < 0 || is_joint(cur, next)) {
        c.ok = false;
        break;
      }
      c.length += (pos[cur] - pos[next]).norm();
      prev = cur;
      cur = next;
    }
    c.end = cur;
    return c;
  }
  int degree(int v) const { return static_cast<int>(adj[v].size()); }
  // Merge b into a.
  void merge(int a, int b, bool move_position) {
    if (move_position) {
      const double wa = std::max(weight[a], 1e-9), wb = std::max(weight[b], 1e-9);
      pos[a] = (wa * pos[a] + wb * pos[b]) / (wa + wb);
    }
    weight[a] += weight[b];
    for (int n : adj[b]) {
      adj[n].erase(b);
      const bool j = is_joint(b, n);
      if (j) joint.erase({std::min(b, n), std::max(b, n)});
      if (n != a) {
        adj[n].insert(a);
        adj[a].insert(n);
        if (j) joint.insert({std::min(a, n), std::max(a, n)});
      }
    }
    adj[b].clear();
    adj[a].erase(b);
    alive[b] = false;
    redirect[b] = a;
  }
};

}  // namespace

CleanupStats cleanup_skeleton(Skeleton& skel, const TriangleMesh& mesh, double D,
                              const SkeletonCleanupOptions& o) {
  CleanupStats stats;
  const int n = skel.n_nodes();
  if (n == 0) return stats;
  WorkGraph g;
  g.pos.resize(n);
  g.weight.assign(n, 0.0);
  g.adj.resize(n);
  g.redirect.resize(n);
  std::iota(g.redirect.begin(), g.redirect.end(), 0);
  g.alive.assign(n, true);
  for (int i = 0; i < n; ++i) g.pos[i] = skel.positions.row(i).transpose();
  for (int v : skel.vertex_node)
    if (v >= 0 && v < n) g.weight[v] += 1.0;
  for (size_t e = 0; e < skel.edges.size(); ++e) {
    const int a = skel.edges[e][0], b = skel.edges[e][1];
    g.adj[a].insert(b);
    g.adj[b].insert(a);
    if (e < skel.edge_is_joint.size() && skel.edge_is_joint[e]) g.joint.insert({std::min(a, b), std::max(a, b)});
  }

  // 1. Contract short edges, shortest first (re-evaluated after each contraction).
  const double merge_len = o.merge_length_ratio * D;
  while (true) {
    double best = merge_len;
    int ba = -1, bb = -1;
    for (int a = 0; a < n; ++a) {
      if (!g.alive[a]) continue;
      for (int b : g.adj[a]) {
        if (b <= a || g.is_joint(a, b)) continue;
        const double len = (g.pos[a] - g.pos[b]).norm();
        if (len < best) {
          best = len;
          ba = a;
          bb = b;
        }
      }
    }
    if (ba < 0) break;
    g.merge(ba, bb, true);
    ++stats.merged_nodes;
  }

  // Radius estimate per alive node from the current assignment.
  auto radii = [&]() {
    std::vector<double> sum(n, 0.0), cnt(n, 0.0);
    for (size_t v = 0; v < skel.vertex_node.size(); ++v) {
      if (skel.vertex_node[v] < 0) continue;
      const int node = g.find(skel.vertex_node[v]);
      sum[node] += (mesh.V.row(static_cast<Eigen::Index>(v)).transpose() - g.pos[node]).norm();
      cnt[node] += 1.0;
    }
    for (int i = 0; i < n; ++i) sum[i] = cnt[i] > 0 ? sum[i] / cnt[i] : 0.0;
    return sum;
  };

  // 2. Spur removal.
  const double spur_len = o.spur_length_ratio * D;
  while (true) {
    const std::vector<double> rad = radii();
    std::vector<std::vector<int>> verts_of(n);
    for (size_t v = 0; v < skel.vertex_node.size(); ++v)
      if (skel.vertex_node[v] >= 0) verts_of[g.find(skel.vertex_node[v])].push_back(static_cast<int>(v));
    struct Spur {
      double length;
      int junction;
      std::vector<int> nodes;
    };
    std::vector<Spur> spurs;
    for (int s = 0; s < n; ++s) {
      if (!g.alive[s] || g.degree(s) != 1) continue;
      const WorkGraph::Chain ch = g.walk(s, *g.adj[s].begin());
      const int cur = ch.end;
      if (!ch.ok || g.degree(cur) < 3) continue;  // a plain path or a joint: not a spur
      Spur sp{ch.length, -1, {s}};
      sp.nodes.insert(sp.nodes.end(), ch.interior.begin(), ch.interior.end());
      sp.junction = cur;
      double extent = 0.0;
      for (int x : sp.nodes)
        for (int v : verts_of[x])
          extent = std::max(extent, (mesh.V.row(v).transpose() - g.pos[cur]).norm());
      if (sp.length < spur_len || extent < o.spur_radius_factor * rad[cur])
        spurs.push_back(std::move(sp));
    }
    if (spurs.empty()) break;
    std::sort(spurs.begin(), spurs.end(), [](const Spur& a, const Spur& b) {
      return a.length < b.length || (a.length == b.length && a.nodes[0] < b.nodes[0]);
    });
    int removed_this_pass = 0;
    for (const Spur& sp : spurs) {
      if (!g.alive[sp.junction] || g.degree(sp.junction) < 3) continue;
      bool intact = true;
      for (int x : sp.nodes) intact = intact && g.alive[x];
      if (!intact) continue;
      for (auto it = sp.nodes.rbegin(); it != sp.nodes.rend(); ++it) {
        g.merge(sp.junction, *it, false);
        ++stats.removed_nodes;
      }
      ++stats.removed_spurs;
      ++removed_this_pass;
    }
    if (removed_this_pass == 0) break;
  }

  // 3. Junction merging: contract short junction-to-junction paths, shortest first.
  if (o.junction_merge_factor > 0) {
    while (true) {
      const std::vector<double> rad = radii();
      double best = std::numeric_limits<double>::infinity();
      std::vector<int> best_path;
      for (int a = 0; a < n; ++a) {
        if (!g.alive[a] || g.degree(a) < 3) continue;
        for (int first : g.adj[a]) {
          const WorkGraph::Chain ch = g.walk(a, first);
          const int cur = ch.end;
          if (!ch.ok || cur == a || g.degree(cur) < 3 || cur < a) continue;
          std::vector<int> path = {a};
          path.insert(path.end(), ch.interior.begin(), ch.interior.end());
          path.push_back(cur);
          const double len = ch.length;
          const double limit = o.junction_merge_factor * std::max(rad[a], rad[cur]);
          if (len < limit && len < best) {
            best = len;
            best_path = path;
          }
        }
      }
      if (best_path.empty()) break;
      const int keep = best_path.front();
      for (size_t k = 1; k < best_path.size(); ++k) g.merge(keep, best_path[k], true);
      ++stats.merged_junctions;
    }
  }

  // 4. Compact.
  std::vector<int> new_id(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (g.alive[i]) new_id[i] = m++;
  Skeleton out;
  out.positions.resize(m, 3);
  out.node_component.assign(m, 0);
  for (int i = 0; i < n; ++i)
    if (g.alive[i]) {
      out.positions.row(new_id[i]) = g.pos[i].transpose();
      if (i < static_cast<int>(skel.node_component.size())) out.node_component[new_id[i]] = skel.node_component[i];
    }
  for (int a = 0; a < n; ++a) {
    if (!g.alive[a]) continue;
    for (int b : g.adj[a])
      if (b > a) {
        out.edges.push_back({new_id[a], new_id[b]});
        out.edge_is_joint.push_back(g.is_joint(a, b));
      }
  }
  out.vertex_node.resize(skel.vertex_node.size());
  for (size_t v = 0; v < skel.vertex_node.size(); ++v)
    out.vertex_node[v] = skel.vertex_node[v] < 0 ? -1 : new_id[g.find(skel.vertex_node[v])];
  normalize_skeleton(out);
  update_node_radii(out, mesh);
  skel = std::move(out);
  return stats;
}

}  // namespace symcorr
