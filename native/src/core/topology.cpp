#include "symcorr/core/topology.h"

#include <algorithm>
#include <numeric>

#include "symcorr/core/disjoint_sets.h"

namespace symcorr {
namespace {

bool kept(const std::vector<bool>& keep, int f) { return keep.empty() || keep[f]; }

}  // namespace

FaceComponents face_components(const TriangleMesh& mesh, const std::vector<bool>& keep) {
  const int nv = mesh.n_vertices(), nf = mesh.n_faces();
  DisjointSets sets(nv);
  for (int f = 0; f < nf; ++f) {
    if (!kept(keep, f)) continue;
    for (int k = 1; k < 3; ++k) sets.unite(mesh.F(f, k), mesh.F(f, 0));
  }
  FaceComponents out;
  out.face_component.assign(nf, -1);
  out.vertex_component.assign(nv, -1);
  std::vector<int> root_id(nv, -1);
  for (int f = 0; f < nf; ++f) {
    if (!kept(keep, f)) continue;
    const int r = sets.find(mesh.F(f, 0));
    if (root_id[r] < 0) root_id[r] = out.count++;
    out.face_component[f] = root_id[r];
    for (int k = 0; k < 3; ++k) out.vertex_component[mesh.F(f, k)] = root_id[r];
  }
  return out;
}

std::vector<EdgeUse> edge_uses(const TriangleMesh& mesh, const std::vector<bool>& keep) {
  std::vector<std::pair<int, int>> half;
  half.reserve(3 * mesh.F.rows());
  for (int f = 0; f < mesh.n_faces(); ++f) {
    if (!kept(keep, f)) continue;
    for (int k = 0; k < 3; ++k) {
      int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      half.emplace_back(a, b);
    }
  }
  std::sort(half.begin(), half.end());
  std::vector<EdgeUse> out;
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j] == half[i]) ++j;
    out.push_back({half[i].first, half[i].second, static_cast<int>(j - i)});
    i = j;
  }
  return out;
}

std::vector<std::vector<int>> vertex_adjacency(const TriangleMesh& mesh,
                                               const std::vector<bool>& keep) {
  std::vector<std::vector<int>> adj(mesh.n_vertices());
  for (int f = 0; f < mesh.n_faces(); ++f) {
    if (!kept(keep, f)) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      if (a == b) continue;
      adj[a].push_back(b);
      adj[b].push_back(a);
    }
  }
  for (auto& l : adj) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  return adj;
}

}  // namespace symcorr
