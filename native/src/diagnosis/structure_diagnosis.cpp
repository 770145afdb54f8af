#include "symcorr/diagnosis/structure_diagnosis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <set>

#include "symcorr/core/disjoint_sets.h"
#include "symcorr/geodesics/skeleton_geodesics.h"

namespace symcorr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Adj {
  std::vector<std::vector<std::pair<int, int>>> nb;  // (node, edge)
  explicit Adj(const Skeleton& s) : nb(s.n_nodes()) {
    for (int e = 0; e < s.n_edges(); ++e) {
      nb[s.edges[e][0]].push_back({s.edges[e][1], e});
      nb[s.edges[e][1]].push_back({s.edges[e][0], e});
    }
  }
};

void mark_weak(const Skeleton& s, StructureInfo& st, int e) {
  if (st.weak_edge[e]) return;
  st.weak_edge[e] = true;
  st.weak_connecters.push_back({s.edges[e][0], s.edges[e][1]});
}

// Arc length of a node path.
double path_length(const Skeleton& s, const std::vector<int>& path) {
  double len = 0.0;
  for (size_t i = 1; i < path.size(); ++i) len += (s.positions.row(path[i]) - s.positions.row(path[i - 1])).norm();
  return len;
}

// Multi-source Dijkstra from the nodes of the dominating core paths (`dominates`), labelled by
// core path; ignores weak edges.
void scope(const Skeleton& s, StructureInfo& st, const Adj& adj, const std::vector<bool>& dominates) {
  const int n = s.n_nodes();
  std::vector<double> dist(n, kInf);
  st.core_of.assign(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  for (size_t c = 0; c < st.core_paths.size(); ++c)
    if (dominates[c])
      for (int v : st.core_paths[c])
      if (dist[v] > 0) {
        dist[v] = 0;
        st.core_of[v] = static_cast<int>(c);
        pq.push({0.0, v});
      }
  while (!pq.empty()) {
    const auto [d, v] = pq.top();
    pq.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, e] : adj.nb[v]) {
      if (st.weak_edge[e]) continue;
      const double nd = d + skeleton_edge_length(s, e);
      if (nd < dist[w] || (nd == dist[w] && st.core_of[v] < st.core_of[w])) {
        dist[w] = nd;
        st.core_of[w] = st.core_of[v];
        pq.push({nd, w});
      }
    }
  }
}

}  // namespace

int skeleton_parts(const Skeleton& s, const std::vector<bool>& blocked, std::vector<int>& part) {
  const int n = s.n_nodes();
  DisjointSets sets(n);
  for (int e = 0; e < s.n_edges(); ++e)
    if (blocked.empty() || !blocked[e]) sets.unite(s.edges[e][0], s.edges[e][1]);
  part.assign(n, -1);
  int count = 0;
  std::vector<int> id(n, -1);
  for (int v = 0; v < n; ++v) {
    const int r = sets.find(v);
    if (id[r] < 0) id[r] = count++;
    part[v] = id[r];
  }
  return count;
}

StructureInfo diagnose_structure(const Skeleton& s, const SymmetryInfo& sym, std::vector<bool>& is_feature,
                                 const DiagnosisOptions& o) {
  StructureInfo st;
  const int n = s.n_nodes();
  const Adj adj(s);
  const auto deg = skeleton_branch_degrees(s);
  st.core_paths = sym.axes;
  std::set<int> core;
  for (const auto& p : st.core_paths)
    for (int v : p)
      if (deg[v] >= 3) core.insert(v);
  st.core_nodes.assign(core.begin(), core.end());
  st.weak_edge.assign(s.n_edges(), false);
  std::set<int> critical, gluing;

  // Joint edges between mesh components are weak from the start.
  for (int e = 0; e < s.n_edges(); ++e)
    if (e < static_cast<int>(s.edge_is_joint.size()) && s.edge_is_joint[e]) {
      mark_weak(s, st, e);
      critical.insert(s.edges[e][0]);
      critical.insert(s.edges[e][1]);
    }

  // Components scoping by the major core paths.
  std::vector<double> core_len;
  for (const auto& p : st.core_paths) core_len.push_back(path_length(s, p));
  const double longest = core_len.empty() ? 0.0 : *std::max_element(core_len.begin(), core_len.end());
  std::vector<bool> dominates(st.core_paths.size(), true);
  int n_dominating = 0;
  for (size_t c = 0; c < core_len.size(); ++c) {
    dominates[c] = longest <= 0.0 || core_len[c] >= o.min_scoping_core_share * longest;
    n_dominating += dominates[c];
  }
  scope(s, st, adj, dominates);
  if (o.components_scoping && n_dominating > 1) {
    for (int e = 0; e < s.n_edges(); ++e) {
      const int a = s.edges[e][0], b = s.edges[e][1];
      if (st.weak_edge[e] || st.core_of[a] < 0 || st.core_of[b] < 0 || st.core_of[a] == st.core_of[b]) continue;
      mark_weak(s, st, e);
      critical.insert(a);
      critical.insert(b);
    }
  }

  // Unity adjusting on symmetric junction pairs.
  if (o.unity_adjusting) {
    for (const auto& pr : sym.pairs) {
      const int a = pr[0], b = pr[1];
      if (deg[a] == deg[b]) continue;
      const int big = deg[a] > deg[b] ? a : b, small = big == a ? b : a;
      // Links leaving `big` and `small` away from the core (not through the pair's own link).
      auto outgoing = [&](int v) {
        std::vector<const SkeletonLink*> out;
        for (const auto& L : sym.links) {
          if (L.from != v && L.to != v) continue;
          const int other = L.from == v ? L.to : L.from;
          if (sym.symmetry_core[v] >= 0 && st.core_of[other] == st.core_of[v] &&
              std::find(L.nodes.begin(), L.nodes.end(), sym.symmetry_core[v]) != L.nodes.end())
            continue;
          out.push_back(&L);
        }
        return out;
      };
      auto in_big = outgoing(big), in_small = outgoing(small);
      // Drop from in_big the link towards the core (shortest skeleton path to the core node).
      const int core_node = sym.symmetry_core[big];
      if (core_node >= 0) {
        const auto path = skeleton_shortest_path(s, big, core_node, st.weak_edge);
        if (path.size() >= 2) {
          const int toward = path[1];
          in_big.erase(std::remove_if(in_big.begin(), in_big.end(),
                                      [&](const SkeletonLink* L) {
                                        return (L->from == big && L->nodes[1] == toward) ||
                                               (L->to == big && L->nodes[L->nodes.size() - 2] == toward);
                                      }),
                       in_big.end());
        }
        const auto path_s = skeleton_shortest_path(s, small, core_node, st.weak_edge);
        if (path_s.size() >= 2) {
          const int toward = path_s[1];
          in_small.erase(std::remove_if(in_small.begin(), in_small.end(),
                                        [&](const SkeletonLink* L) {
                                          return (L->from == small && L->nodes[1] == toward) ||
                                                 (L->to == small && L->nodes[L->nodes.size() - 2] == toward);
                                        }),
                         in_small.end());
        }
      }
      // Match links by length; unmatched links of `big` are glued-on parts.
      std::vector<bool> used(in_small.size(), false);
      bool glued = false;
      for (const SkeletonLink* L : in_big) {
        int best = -1;
        double best_diff = o.unity_length_tolerance;
        for (size_t k = 0; k < in_small.size(); ++k) {
          if (used[k]) continue;
          const double d = std::abs(L->length - in_small[k]->length) / std::max(1e-12, 0.5 * (L->length + in_small[k]->length));
          if (d < best_diff) {
            best_diff = d;
            best = static_cast<int>(k);
          }
        }
        if (best >= 0) {
          used[best] = true;
          continue;
        }
        // A dead-end extra branch (an ear, a thumb) is a shape difference, not a gluing:
        // only links that lead on to another junction (glued onto another part) are cut.
        const int far = L->from == big ? L->to : L->from;
        if (deg[far] < 3) continue;
        // A glued-on part closes a loop: without the link, its far junction still reaches the
        // core through the part it is glued to. A link into a dead-end subtree (a hand whose
        // fingers branch differently from the other hand's) is a shape difference.
        if (core_node >= 0) {
          std::vector<bool> blocked = st.weak_edge;
          for (int e : L->edges) blocked[e] = true;
          if (!std::isfinite(skeleton_distances(s, far, blocked)[core_node])) continue;
        }
        mark_weak(s, st, L->from == big ? L->edges.front() : L->edges.back());
        glued = true;
      }
      if (glued) gluing.insert(big);
    }
  }

  // Genus reduction: break cycles that pass through a core node.
  if (o.genus_reduction && !st.core_nodes.empty()) {
    const Eigen::VectorXd dcore = skeleton_distances(s, st.core_nodes, st.weak_edge);
    for (int guard = 0; guard < s.n_edges(); ++guard) {
      // Find one cycle through a core node with a spanning forest.
      std::vector<int> parent(n, -1), parent_edge(n, -1), depth(n, -1);
      int cyc_edge = -1;
      for (int root = 0; root < n && cyc_edge < 0; ++root) {
        if (depth[root] >= 0) continue;
        depth[root] = 0;
        std::vector<int> stack = {root};
        while (!stack.empty() && cyc_edge < 0) {
          const int v = stack.back();
          stack.pop_back();
          for (const auto& [w, e] : adj.nb[v]) {
            if (st.weak_edge[e] || e == parent_edge[v]) continue;
            if (depth[w] < 0) {
              depth[w] = depth[v] + 1;
              parent[w] = v;
              parent_edge[w] = e;
              stack.push_back(w);
            } else if (depth[w] <= depth[v]) {
              // Non-tree edge: cycle = tree paths of v and w to their meeting point + e.
              std::vector<int> cyc_nodes, cyc_edges = {e};
              int x = v, y = w;
              while (x != y) {
                if (depth[x] >= depth[y]) {
                  cyc_nodes.push_back(x);
                  cyc_edges.push_back(parent_edge[x]);
                  x = parent[x];
                } else {
                  cyc_nodes.push_back(y);
                  cyc_edges.push_back(parent_edge[y]);
                  y = parent[y];
                }
              }
              cyc_nodes.push_back(x);
              const bool through_core = std::any_of(cyc_nodes.begin(), cyc_nodes.end(),
                                                    [&](int c) { return core.count(c) > 0; });
              if (!through_core) continue;
              // Gluing point: feature node on the loop, not a core node, farthest from the core per breadth.
              int g = -1;
              double best = -1;
              for (int c : cyc_nodes) {
                if (core.count(c) || !(is_feature[c] || deg[c] >= 3)) continue;
                const double score = (std::isfinite(dcore[c]) ? dcore[c] : 0.0) / std::max(s.radius[c], 1e-12);
                if (score > best) {
                  best = score;
                  g = c;
                }
              }
              int cut = -1;
              if (g >= 0) {
                double thinnest = kInf;
                for (int ce : cyc_edges) {
                  const int a = s.edges[ce][0], b = s.edges[ce][1];
                  if (a != g && b != g) continue;
                  const double r = 0.5 * (s.radius[a] + s.radius[b]);
                  if (r < thinnest) {
                    thinnest = r;
                    cut = ce;
                  }
                }
                gluing.insert(g);
              } else {
                cut = e;  // no feature node besides core nodes: cut the closing edge
              }
              cyc_edge = cut;
              break;
            }
          }
        }
      }
      if (cyc_edge < 0) break;
      mark_weak(s, st, cyc_edge);
    }
  }

  // Trunk distance: distance to the nearest core node (ignoring weak connecters).
  st.trunk_distance.assign(n, kInf);
  if (!st.core_nodes.empty()) {
    const Eigen::VectorXd d = skeleton_distances(s, st.core_nodes, st.weak_edge);
    for (int v = 0; v < n; ++v) st.trunk_distance[v] = d[v];
  }
  st.n_parts = skeleton_parts(s, st.weak_edge, st.part);
  for (int c : critical) {
    if (!is_feature[c]) {
      is_feature[c] = true;
      st.promoted.push_back(c);
    }
  }
  for (int gp : gluing) is_feature[gp] = true;
  st.critical_nodes.assign(critical.begin(), critical.end());
  st.gluing_points.assign(gluing.begin(), gluing.end());
  return st;
}

}  // namespace symcorr
