#include "symcorr/features/skeleton_links.h"

#include <algorithm>

namespace symcorr {

std::vector<SkeletonLink> skeleton_links(const Skeleton& skel, const std::vector<bool>& is_feature) {
  const int n = skel.n_nodes();
  std::vector<std::vector<std::pair<int, int>>> adj(n);  // (neighbour, edge)
  for (int e = 0; e < skel.n_edges(); ++e) {
    adj[skel.edges[e][0]].push_back({skel.edges[e][1], e});
    adj[skel.edges[e][1]].push_back({skel.edges[e][0], e});
  }
  for (auto& l : adj) std::sort(l.begin(), l.end());
  std::vector<bool> used(skel.n_edges(), false);
  std::vector<SkeletonLink> links;
  auto walk = [&](int start, int first_nb, int first_edge) {
    SkeletonLink link;
    link.from = start;
    link.nodes = {start};
    link.arc = {0.0};
    int prev = start, cur = first_nb, e = first_edge;
    while (true) {
      used[e] = true;
      link.edges.push_back(e);
      link.arc.push_back(link.arc.back() + (skel.positions.row(cur) - skel.positions.row(prev)).norm());
      link.nodes.push_back(cur);
      if (is_feature[cur] || adj[cur].size() != 2) break;
      int next = -1, next_e = -1;
      for (const auto& [nb, ne] : adj[cur])
        if (ne != e) {
          next = nb;
          next_e = ne;
        }
      if (next < 0 || used[next_e]) break;
      prev = cur;
      cur = next;
      e = next_e;
    }
    link.to = link.nodes.back();
    link.length = link.arc.back();
    links.push_back(std::move(link));
  };
  for (int s = 0; s < n; ++s) {
    if (!is_feature[s]) continue;
    for (const auto& [nb, e] : adj[s])
      if (!used[e]) walk(s, nb, e);
  }
  // Cycles made only of regular nodes (no feature node on them): start anywhere.
  for (int e = 0; e < skel.n_edges(); ++e)
    if (!used[e]) walk(skel.edges[e][0], skel.edges[e][1], e);
  return links;
}

SkeletonLink reversed_link(const SkeletonLink& link) {
  SkeletonLink r;
  r.from = link.to;
  r.to = link.from;
  r.nodes.assign(link.nodes.rbegin(), link.nodes.rend());
  r.edges.assign(link.edges.rbegin(), link.edges.rend());
  r.length = link.length;
  r.arc.resize(link.arc.size());
  for (size_t i = 0; i < link.arc.size(); ++i) r.arc[i] = link.length - link.arc[link.arc.size() - 1 - i];
  return r;
}

}  // namespace symcorr
