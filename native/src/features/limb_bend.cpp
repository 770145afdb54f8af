#include "symcorr/features/limb_bend.h"

#include "symcorr/geodesics/skeleton_geodesics.h"

#include <Eigen/Geometry>
#include <cmath>

namespace symcorr {
namespace {

// Nodes from an end to its first junction (or to the last node of a chain without one).
std::vector<int> limb_nodes(const std::vector<std::vector<int>>& adjacent, int end) {
  std::vector<int> path{end};
  int previous = -1, current = end;
  while (true) {
    if (current != end && adjacent[current].size() >= 3) break;
    int next = -1, count = 0;
    for (int n : adjacent[current])
      if (n != previous) {
        next = n;
        ++count;
      }
    if (count != 1) break;
    previous = current;
    current = next;
    path.push_back(current);
    if (path.size() > adjacent.size()) break;  // a loop without junction
  }
  return path;
}

}  // namespace

std::vector<double> limb_bend_chirality(const Skeleton& s, const std::vector<FeatureNode>& features,
                                        const std::vector<int>& partner) {
  const int F = static_cast<int>(features.size());
  std::vector<double> c(F, 0.0);
  std::vector<std::vector<int>> adjacent(s.n_nodes());
  for (const auto& e : s.edges) {
    adjacent[e[0]].push_back(e[1]);
    adjacent[e[1]].push_back(e[0]);
  }
  auto is_end = [&](int f) { return f >= 0 && f < F && adjacent[features[f].node].size() == 1; };
  for (int f = 0; f < F; ++f) {
    const int g = f < static_cast<int>(partner.size()) ? partner[f] : -1;
    if (!is_end(f) || !is_end(g)) continue;
    const std::vector<int> limb = limb_nodes(adjacent, features[f].node);
    const std::vector<int> other = limb_nodes(adjacent, features[g].node);
    if (limb.size() < 3 || other.size() < 3) continue;
    const Eigen::Vector3d end = s.positions.row(limb[0]).transpose();
    const Eigen::Vector3d a = point_along_path(s, limb, 0.15), b = point_along_path(s, limb, 0.45);
    const Eigen::Vector3d toward = point_along_path(s, other, 0.8) - point_along_path(s, limb, 0.8);
    const Eigen::Vector3d distal = end - a, proximal = a - b;
    const double scale = distal.norm() * proximal.norm() * toward.norm();
    const double v = scale > 0 ? proximal.cross(distal).dot(toward) / scale : 0.0;
    c[f] = std::isfinite(v) ? v : 0.0;
  }
  return c;
}

}  // namespace symcorr
