#include "symcorr/skeleton/fill_holes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <map>
#include <set>
#include <tuple>

namespace symcorr {

HoleFillResult fill_holes(const TriangleMesh& mesh, int max_loop_edges) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  HoleFillResult res;
  res.mesh = mesh;
  // Directed half-edges of faces; a boundary half-edge has no twin.
  std::set<std::pair<int, int>> half;
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) half.insert({mesh.F(f, k), mesh.F(f, (k + 1) % 3)});
  // Hole loop edges run opposite to the face edges: face a->b without b->a gives hole edge b->a.
  std::map<int, int> next;
  bool pinched = false;
  for (const auto& h : half)
    if (!half.count({h.second, h.first})) {
      if (next.count(h.second)) pinched = true;
      next[h.second] = h.first;
    }
  if (pinched) return res;
  std::vector<std::vector<int>> loops;
  std::set<int> visited;
  for (const auto& kv : next) {
    if (visited.count(kv.first)) continue;
    std::vector<int> loop;
    int v = kv.first;
    while (!visited.count(v)) {
      visited.insert(v);
      loop.push_back(v);
      auto it = next.find(v);
      if (it == next.end()) return res;  // open chain: broken boundary
      v = it->second;
    }
    if (v != kv.first) return res;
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
