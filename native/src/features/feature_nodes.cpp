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

std::vector<bool> tip_junction_nodes(const Skeleton& skel, const std::vector<SkeletonLink>& links,
                                     const std::vector<bool>& is_end, const TipJunctionRule& rule) {
  const int n = skel.n_nodes();
  std::vector<bool> tip(n, false);
  if (rule.stub_factor <= 0) return tip;
  std::vector<int> inner(n, 0), stubs(n, 0);
  std::vector<double> limb(n, 0.0);
  std::vector<bool> short_stubs(n, true);
  auto visit = [&](int v, int other, double length) {
    if (v < 0 || v >= n || skel.kind[v] != NodeKind::Junction) return;
    if (other != v && other >= 0 && other < n && is_end[other]) {
      ++stubs[v];
      const double r = v < skel.radius.size() ? skel.radius[v] : 0.0;
      short_stubs[v] = short_stubs[v] && length < rule.stub_factor * r;
    } else {
      ++inner[v];
      limb[v] = length;
    }
  };
  for (const SkeletonLink& L : links) {
    visit(L.from, L.to, L.length);
    if (L.to != L.from) visit(L.to, L.from, L.length);
  }
  for (int v = 0; v < n; ++v) {
    const double r = v < skel.radius.size() ? skel.radius[v] : 0.0;
    tip[v] = r > 0 && inner[v] == 1 && stubs[v] >= 2 && short_stubs[v] && limb[v] >= rule.limb_factor * r;
  }
  return tip;
}

std::vector<bool> find_tip_junctions(const Skeleton& skel, const std::vector<FeatureNode>& features,
                                     const std::vector<SkeletonLink>& links, const TipJunctionRule& rule) {
  std::vector<bool> is_end(skel.n_nodes(), false);
  for (const FeatureNode& f : features) is_end[f.node] = f.kind == NodeKind::End;
  const std::vector<bool> node_tip = tip_junction_nodes(skel, links, is_end, rule);
  std::vector<bool> tip(features.size(), false);
  for (size_t f = 0; f < features.size(); ++f)
    tip[f] = features[f].kind == NodeKind::Junction && node_tip[features[f].node];
  return tip;
}

}  // namespace symcorr
