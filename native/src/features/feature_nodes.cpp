#include "symcorr/features/feature_nodes.h"

#include <limits>

#include "symcorr/core/exceptions.h"

namespace symcorr {

int feature_surface_vertex(const Skeleton& skel, const TriangleMesh& mesh, int node) {
  const Eigen::RowVector3d p = skel.positions.row(node);
  // Joint edges (a prop touching the body) do not make an end a regular node.
  const auto adj = skeleton_branch_adjacency(skel);
  const bool is_end = adj[node].size() == 1;
  int best = -1;
  if (is_end) {
    // Terminal link: from the end back to the first node that is not regular.
    std::vector<bool> on_link(skel.n_nodes(), false);
    on_link[node] = true;
    int prev = node, cur = adj[node][0];
    while (adj[cur].size() == 2 && !on_link[cur]) {
      on_link[cur] = true;
      const int next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
      prev = cur;
      cur = next;
    }
    const Eigen::RowVector3d base = skel.positions.row(cur);  // junction (or other end) of the link
    // Tip: among the vertices of the terminal link, the farthest from its base.
    double best_d = -1.0;
    for (int v = 0; v < mesh.n_vertices(); ++v) {
      if (!on_link[skel.vertex_node[v]]) continue;
      const double d = (mesh.V.row(v) - base).squaredNorm();
      if (d > best_d) {
        best_d = d;
        best = v;
      }
    }
  } else {
    double best_d = std::numeric_limits<double>::infinity();
    for (int v = 0; v < mesh.n_vertices(); ++v) {
      if (skel.vertex_node[v] != node) continue;
      const double d = (mesh.V.row(v) - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
  }
  if (best >= 0) return best;
  // No vertex maps to the node: nearest vertex overall.
  double best_d = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const double d = (mesh.V.row(v) - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = v;
    }
  }
  return best;
}

std::vector<FeatureNode> find_feature_nodes(const Skeleton& skel, const TriangleMesh& mesh) {
  if (static_cast<int>(skel.vertex_node.size()) != mesh.n_vertices())
    throw InvalidInputError("skeleton maps " + std::to_string(skel.vertex_node.size()) +
                            " vertices but the mesh has " + std::to_string(mesh.n_vertices()));
  std::vector<FeatureNode> out;
  for (int i = 0; i < skel.n_nodes(); ++i) {
    if (skel.kind[i] == NodeKind::Regular) continue;
    out.push_back({i, skel.kind[i], feature_surface_vertex(skel, mesh, i)});
  }
  return out;
}

}  // namespace symcorr
