#include "symcorr/skeleton/fill_holes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

namespace symcorr {

HoleFillResult fill_holes(const TriangleMesh& mesh, int max_loop_edges) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  HoleFillResult res;
  res.mesh = mesh;
  // Directed half-edges of faces (sorted); a boundary half-edge has no twin.
  std::vector<std::pair<int, int>> half;
  half.reserve(3 * static_cast<size_t>(mesh.n_faces()));
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) half.push_back({mesh.F(f, k), mesh.F(f, (k + 1) % 3)});
  std::sort(half.begin(), half.end());
  half.erase(std::unique(half.begin(), half.end()), half.end());
  auto has_half = [&](int a, int b) { return std::binary_search(half.begin(), half.end(), std::make_pair(a, b)); };
  // Hole loop edges run opposite to the face edges: face a->b without b->a gives hole edge b->a.
  const int nv = mesh.n_vertices();
  std::vector<int> next(nv, -1);
  bool pinched = false;
  for (const auto& h : half)
    if (!has_half(h.second, h.first)) {
      if (next[h.second] >= 0) pinched = true;
      next[h.second] = h.first;
    }
  if (pinched) return res;
  // Loops in the order of their smallest start vertex.
  std::vector<std::vector<int>> loops;
  std::vector<bool> visited(nv, false);
  for (int start = 0; start < nv; ++start) {
    if (next[start] < 0 || visited[start]) continue;
    std::vector<int> loop;
    int v = start;
    while (!visited[v]) {
      visited[v] = true;
      loop.push_back(v);
      if (next[v] < 0) return res;  // open chain: broken boundary
      v = next[v];
    }
    if (v != start) return res;
    loops.push_back(loop);
  }
  std::vector<std::array<int, 3>> patch_all;
  for (const auto& loop : loops) {
    res.largest_hole_edges = std::max<int>(res.largest_hole_edges, static_cast<int>(loop.size()));
    if (static_cast<int>(loop.size()) > max_loop_edges) return res;
    std::vector<std::array<int, 3>> patch;
    if (loop.size() == 3) {
      patch.push_back({loop[0], loop[1], loop[2]});
    } else {
      std::vector<K::Point_3> poly;
      for (int v : loop) poly.emplace_back(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
      std::vector<CGAL::Triple<int, int, int>> tris;
      CGAL::Polygon_mesh_processing::triangulate_hole_polyline(poly, std::back_inserter(tris));
      if (tris.size() != loop.size() - 2) return res;
      for (const auto& t : tris) patch.push_back({loop[t.first], loop[t.second], loop[t.third]});
    }
    // Orientation: the hole edge loop[0]->loop[1] must appear as such in the patch.
    bool agrees = false;
    for (const auto& t : patch)
      for (int k = 0; k < 3; ++k)
        if (t[k] == loop[0] && t[(k + 1) % 3] == loop[1]) agrees = true;
    for (auto t : patch) {
      if (!agrees) std::swap(t[1], t[2]);
      patch_all.push_back(t);
    }
    ++res.holes_filled;
  }
  const Eigen::Index nf = mesh.F.rows();
  res.mesh.F.conservativeResize(nf + static_cast<Eigen::Index>(patch_all.size()), 3);
  for (size_t i = 0; i < patch_all.size(); ++i) {
    res.mesh.F.row(nf + static_cast<Eigen::Index>(i)) << patch_all[i][0], patch_all[i][1], patch_all[i][2];
    res.mesh.face_polygon.push_back(-1);
  }
  res.ok = true;
  return res;
}

}  // namespace symcorr
