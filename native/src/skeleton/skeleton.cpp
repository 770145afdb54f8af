#include "symcorr/skeleton/skeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

#include "symcorr/core/disjoint_sets.h"
#include "symcorr/core/exceptions.h"

namespace symcorr {

const char* node_kind_name(NodeKind kind) {
  switch (kind) {
    case NodeKind::End: return "end";
    case NodeKind::Junction: return "junction";
    case NodeKind::Regular: return "regular";
  }
  return "regular";
}

NodeKind node_kind_from_name(const std::string& name) {
  if (name == "end") return NodeKind::End;
  if (name == "junction") return NodeKind::Junction;
  if (name == "regular") return NodeKind::Regular;
  throw InvalidInputError("unknown node kind '" + name + "' (expected end, junction or regular)");
}

namespace {

std::vector<std::vector<int>> adjacency(const Skeleton& skel, bool with_joint_edges) {
  std::vector<std::vector<int>> adj(skel.n_nodes());
  for (size_t e = 0; e < skel.edges.size(); ++e) {
    if (!with_joint_edges && e < skel.edge_is_joint.size() && skel.edge_is_joint[e]) continue;
    adj[skel.edges[e][0]].push_back(skel.edges[e][1]);
    adj[skel.edges[e][1]].push_back(skel.edges[e][0]);
  }
  for (auto& l : adj) std::sort(l.begin(), l.end());
  return adj;
}

}  // namespace

std::vector<std::vector<int>> skeleton_adjacency(const Skeleton& skel) { return adjacency(skel, true); }

std::vector<std::vector<int>> skeleton_branch_adjacency(const Skeleton& skel) { return adjacency(skel, false); }

std::vector<int> skeleton_degrees(const Skeleton& skel) {
  std::vector<int> deg(skel.n_nodes(), 0);
  for (const auto& e : skel.edges) {
    ++deg[e[0]];
    ++deg[e[1]];
  }
  return deg;
}

std::vector<int> skeleton_branch_degrees(const Skeleton& skel) {
  std::vector<int> deg(skel.n_nodes(), 0);
  for (size_t e = 0; e < skel.edges.size(); ++e) {
    if (e < skel.edge_is_joint.size() && skel.edge_is_joint[e]) continue;
    ++deg[skel.edges[e][0]];
    ++deg[skel.edges[e][1]];
  }
  return deg;
}

void update_node_kinds(Skeleton& skel) {
  const auto deg = skeleton_branch_degrees(skel);
  skel.kind.resize(skel.n_nodes());
  for (int i = 0; i < skel.n_nodes(); ++i)
    skel.kind[i] = deg[i] <= 1 ? NodeKind::End : (deg[i] == 2 ? NodeKind::Regular : NodeKind::Junction);
}

int skeleton_component_count(const Skeleton& skel) {
  const int n = skel.n_nodes();
  DisjointSets sets(n);
  int comps = n;
  for (const auto& e : skel.edges)
    if (sets.unite(e[0], e[1])) --comps;
  return comps;
}

int skeleton_cycle_count(const Skeleton& skel) {
  return skel.n_edges() - skel.n_nodes() + skeleton_component_count(skel);
}

double skeleton_edge_length(const Skeleton& skel, int e) {
  return (skel.positions.row(skel.edges[e][0]) - skel.positions.row(skel.edges[e][1])).norm();
}

void validate_skeleton(const Skeleton& skel, int n_mesh_vertices) {
  const int n = skel.n_nodes();
  auto fail = [](const std::string& m) { throw InvalidInputError("invalid skeleton: " + m); };
  if (n == 0) fail("it has no nodes");
  if (skel.radius.size() != n) fail("radius has " + std::to_string(skel.radius.size()) + " entries for " + std::to_string(n) + " nodes");
  if (static_cast<int>(skel.kind.size()) != n) fail("kind has a wrong size");
  if (!skel.node_component.empty() && static_cast<int>(skel.node_component.size()) != n)
    fail("node_component has a wrong size");
  if (!skel.edge_is_joint.empty() && skel.edge_is_joint.size() != skel.edges.size())
    fail("edge_is_joint has a wrong size");
  for (int i = 0; i < n; ++i) {
    if (!skel.positions.row(i).allFinite()) fail("node " + std::to_string(i) + " has a non-finite position");
    if (!std::isfinite(skel.radius[i]) || skel.radius[i] < 0) fail("node " + std::to_string(i) + " has an invalid radius");
  }
  std::set<std::pair<int, int>> seen;
  for (size_t e = 0; e < skel.edges.size(); ++e) {
    const int a = skel.edges[e][0], b = skel.edges[e][1];
    if (a < 0 || b < 0 || a >= n || b >= n)
      fail("edge " + std::to_string(e) + " refers to a node outside 0.." + std::to_string(n - 1));
    if (a == b) fail("edge " + std::to_string(e) + " is a self loop");
    if (!seen.insert({std::min(a, b), std::max(a, b)}).second) fail("edge " + std::to_string(e) + " is duplicated");
  }
  if (n_mesh_vertices >= 0 && static_cast<int>(skel.vertex_node.size()) != n_mesh_vertices)
    fail("vertex_node has " + std::to_string(skel.vertex_node.size()) + " entries but the mesh has " +
         std::to_string(n_mesh_vertices) + " vertices");
  for (size_t v = 0; v < skel.vertex_node.size(); ++v)
    if (skel.vertex_node[v] < 0 || skel.vertex_node[v] >= n)
      fail("vertex_node[" + std::to_string(v) + "] = " + std::to_string(skel.vertex_node[v]) + " is not a node");
}

void normalize_skeleton(Skeleton& skel) {
  const int n = skel.n_nodes();
  std::vector<std::array<int, 2>> edges;
  std::vector<bool> joint;
  std::set<std::pair<int, int>> seen;
  for (size_t e = 0; e < skel.edges.size(); ++e) {
    int a = skel.edges[e][0], b = skel.edges[e][1];
    if (a == b || a < 0 || b < 0 || a >= n || b >= n) continue;
    if (a > b) std::swap(a, b);
    if (!seen.insert({a, b}).second) continue;
    edges.push_back({a, b});
    joint.push_back(e < skel.edge_is_joint.size() ? bool(skel.edge_is_joint[e]) : false);
  }
  skel.edges = std::move(edges);
  skel.edge_is_joint = std::move(joint);
  if (skel.radius.size() != n) skel.radius = Eigen::VectorXd::Zero(n);
  if (static_cast<int>(skel.node_component.size()) != n) skel.node_component.assign(n, 0);
  update_node_kinds(skel);
}

void update_node_radii(Skeleton& skel, const TriangleMesh& mesh) {
  const int n = skel.n_nodes();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  std::vector<int> count(n, 0);
  for (size_t v = 0; v < skel.vertex_node.size(); ++v) {
    const int node = skel.vertex_node[v];
    if (node < 0 || node >= n) continue;
    sum[node] += (mesh.V.row(static_cast<Eigen::Index>(v)) - skel.positions.row(node)).norm();
    ++count[node];
  }
  skel.radius = Eigen::VectorXd::Zero(n);
  std::vector<bool> known(n, false);
  for (int i = 0; i < n; ++i)
    if (count[i] > 0) {
      skel.radius[i] = sum[i] / count[i];
      known[i] = true;
    }
  // Nodes without vertices: repeatedly average known neighbours (breadth-first fill).
  const auto adj = skeleton_adjacency(skel);
  bool changed = true;
  while (changed) {
    changed = false;
    std::vector<int> newly;
    for (int i = 0; i < n; ++i) {
      if (known[i]) continue;
      double s = 0;
      int c = 0;
      for (int j : adj[i])
        if (known[j]) {
          s += skel.radius[j];
          ++c;
        }
      if (c > 0) {
        skel.radius[i] = s / c;
        newly.push_back(i);
      }
    }
    for (int i : newly) known[i] = true;
    changed = !newly.empty();
  }
}

int refine_vertex_node_map(Skeleton& skel, const TriangleMesh& mesh, int max_iterations) {
  const int nv = mesh.n_vertices();
  if (static_cast<int>(skel.vertex_node.size()) != nv || skel.n_nodes() == 0) return 0;
  std::vector<std::vector<int>> nb(nv);
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      if (a == b) continue;
      nb[a].push_back(b);
      nb[b].push_back(a);
    }
  int changed_total = 0;
  std::vector<int> next = skel.vertex_node;
  for (int it = 0; it < max_iterations; ++it) {
    int changed = 0;
    for (int v = 0; v < nv; ++v) {
      const Eigen::RowVector3d p = mesh.V.row(v);
      int best = skel.vertex_node[v];
      double best_d = (p - skel.positions.row(best)).squaredNorm();
      for (int u : nb[v]) {
        const int c = skel.vertex_node[u];
        if (c == best) continue;
        const double d = (p - skel.positions.row(c)).squaredNorm();
        if (d < best_d || (d == best_d && c < best)) {
          best_d = d;
          best = c;
        }
      }
      next[v] = best;
      changed += best != skel.vertex_node[v];
    }
    skel.vertex_node = next;  // Jacobi-style sweep: independent of vertex order
    changed_total += changed;
    if (changed == 0) break;
  }
  return changed_total;
}

void remap_skeleton_to_mesh(Skeleton& skel, const TriangleMesh& mesh) {
  const int n = skel.n_nodes();
  if (n == 0) throw InvalidInputError("cannot map a skeleton without nodes to the mesh");
  skel.vertex_node.assign(mesh.n_vertices(), 0);
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const Eigen::RowVector3d p = mesh.V.row(v);
    double best = std::numeric_limits<double>::infinity();
    int best_node = 0;
    for (int i = 0; i < n; ++i) {
      const double d = (p - skel.positions.row(i)).squaredNorm();
      if (d < best) {
        best = d;
        best_node = i;
      }
    }
    for (const auto& e : skel.edges) {
      const Eigen::RowVector3d a = skel.positions.row(e[0]), b = skel.positions.row(e[1]);
      const Eigen::RowVector3d ab = b - a;
      const double len2 = ab.squaredNorm();
      if (len2 <= 0) continue;
      const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
      const double d = (p - (a + t * ab)).squaredNorm();
      if (d < best) {
        best = d;
        best_node = t < 0.5 ? e[0] : e[1];
      }
    }
    skel.vertex_node[v] = best_node;
  }
  update_node_radii(skel, mesh);
}

}  // namespace symcorr
