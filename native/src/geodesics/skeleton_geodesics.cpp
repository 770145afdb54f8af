#include "symcorr/geodesics/skeleton_geodesics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <string>
#include <utility>

#include "symcorr/core/exceptions.h"

namespace symcorr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Arc {
  int to;
  int edge;
  double length;
};

/// Validated adjacency (arcs sorted by (to, edge)) of the unblocked edges.
std::vector<std::vector<Arc>> build_graph(const Skeleton& skel, const std::vector<bool>& edge_blocked) {
  const int n = skel.n_nodes(), ne = skel.n_edges();
  if (!edge_blocked.empty() && static_cast<int>(edge_blocked.size()) != ne) {
    std::ostringstream os;
    os << "skeleton geodesics: edge_blocked has " << edge_blocked.size() << " entries, the skeleton has "
       << ne << " edges";
    throw InvalidInputError(os.str());
  }
  if (!skel.positions.allFinite())
    throw InvalidInputError("skeleton geodesics: a node position is not finite");
  std::vector<std::vector<Arc>> adj(n);
  for (int e = 0; e < ne; ++e) {
    const int a = skel.edges[e][0], b = skel.edges[e][1];
    if (a < 0 || a >= n || b < 0 || b >= n) {
      std::ostringstream os;
      os << "skeleton geodesics: edge " << e << " (" << a << ", " << b << ") refers to a node out of [0, "
         << n << ")";
      throw InvalidInputError(os.str());
    }
    if (!edge_blocked.empty() && edge_blocked[e]) continue;
    if (a == b) continue;
    const double len = skeleton_edge_length(skel, e);
    adj[a].push_back({b, e, len});
    adj[b].push_back({a, e, len});
  }
  for (auto& l : adj)
    std::sort(l.begin(), l.end(), [](const Arc& x, const Arc& y) {
      return x.to != y.to ? x.to < y.to : x.edge < y.edge;
    });
  return adj;
}

void check_node(const Skeleton& skel, int v, const char* what) {
  if (v < 0 || v >= skel.n_nodes()) {
    std::ostringstream os;
    os << "skeleton geodesics: " << what << " node " << v << " is out of range [0, " << skel.n_nodes() << ")";
    throw InvalidInputError(os.str());
  }
}

SkeletonPathTree dijkstra(const std::vector<std::vector<Arc>>& adj, const std::vector<int>& sources) {
  const int n = static_cast<int>(adj.size());
  SkeletonPathTree t;
  t.distance = Eigen::VectorXd::Constant(n, kInf);
  t.parent.assign(n, -1);
  t.parent_edge.assign(n, -1);
  t.nearest_source.assign(n, -1);
  std::vector<char> done(n, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  std::vector<int> srcs = sources;
  std::sort(srcs.begin(), srcs.end());
  srcs.erase(std::unique(srcs.begin(), srcs.end()), srcs.end());
  for (int s : srcs) {
    t.distance[s] = 0.0;
    t.nearest_source[s] = s;
    pq.push({0.0, s});
  }
  while (!pq.empty()) {
    const auto [d, u] = pq.top();
    pq.pop();
    if (done[u] || d > t.distance[u]) continue;
    done[u] = 1;
    for (const Arc& a : adj[u]) {
      if (done[a.to]) continue;
      const double nd = d + a.length;
      const int v = a.to;
      if (nd < t.distance[v] || (nd == t.distance[v] && u < t.parent[v])) {
        const bool improved = nd < t.distance[v];
        t.distance[v] = nd;
        t.parent[v] = u;
        t.parent_edge[v] = a.edge;
        t.nearest_source[v] = t.nearest_source[u];
        if (improved) pq.push({nd, v});
      }
    }
  }
  return t;
}

}  // namespace

SkeletonPathTree skeleton_shortest_path_tree(const Skeleton& skel, const std::vector<int>& sources,
                                             const std::vector<bool>& edge_blocked) {
  for (int s : sources) check_node(skel, s, "source");
  return dijkstra(build_graph(skel, edge_blocked), sources);
}

Eigen::VectorXd skeleton_distances(const Skeleton& skel, int source, const std::vector<bool>& edge_blocked) {
  return skeleton_shortest_path_tree(skel, std::vector<int>{source}, edge_blocked).distance;
}

Eigen::VectorXd skeleton_distances(const Skeleton& skel, const std::vector<int>& sources,
                                   const std::vector<bool>& edge_blocked) {
  return skeleton_shortest_path_tree(skel, sources, edge_blocked).distance;
}

Eigen::MatrixXd skeleton_all_pairs_distances(const Skeleton& skel, const std::vector<bool>& edge_blocked) {
  const auto adj = build_graph(skel, edge_blocked);
  const int n = skel.n_nodes();
  Eigen::MatrixXd D(n, n);
  for (int i = 0; i < n; ++i) D.col(i) = dijkstra(adj, {i}).distance;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) D(i, j) = D(j, i) = std::min(D(i, j), D(j, i));
  return D;
}

std::vector<int> skeleton_shortest_path(const Skeleton& skel, int a, int b,
                                        const std::vector<bool>& edge_blocked) {
  check_node(skel, a, "start");
  check_node(skel, b, "end");
  const SkeletonPathTree t = dijkstra(build_graph(skel, edge_blocked), {a});
  if (!std::isfinite(t.distance[b])) return {};
  std::vector<int> path;
  for (int v = b; v >= 0; v = t.parent[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

Eigen::Vector3d point_along_path(const Skeleton& skel, const std::vector<int>& path, double fraction) {
  if (path.empty()) throw InvalidInputError("point_along_path: empty path");
  for (int n : path)
    if (n < 0 || n >= skel.n_nodes())
      throw InvalidInputError("point_along_path: node " + std::to_string(n) + " is out of range");
  std::vector<double> arc(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i)
    arc[i] = arc[i - 1] + (skel.positions.row(path[i]) - skel.positions.row(path[i - 1])).norm();
  const double target = fraction * arc.back();
  size_t i = 0;
  while (i + 1 < path.size() && arc[i] < target) ++i;
  return skel.positions.row(path[i]).transpose();
}

}  // namespace symcorr
