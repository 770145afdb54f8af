#include "symcorr/features/side_relation.h"

#include <cmath>

#include "symcorr/geodesics/skeleton_geodesics.h"

namespace symcorr {
namespace {

signed char sign_if(double v, double at_least) {
  if (!std::isfinite(v) || std::abs(v) < at_least) return 0;
  return v > 0 ? 1 : -1;
}

}  // namespace

Eigen::MatrixX3d lateral_directions(const Skeleton& s, const std::vector<FeatureNode>& features,
                                    const std::vector<int>& partner) {
  const int F = static_cast<int>(features.size());
  Eigen::MatrixX3d l = Eigen::MatrixX3d::Zero(F, 3);
  for (int f = 0; f < F && f < static_cast<int>(partner.size()); ++f) {
    const int g = partner[f];
    if (g <= f || g >= F) continue;  // each pair once, from its smaller feature
    const std::vector<int> path = skeleton_shortest_path(s, features[f].node, features[g].node);
    if (path.size() < 2) continue;
    const Eigen::RowVector3d d = (point_along_path(s, path, 0.25) - point_along_path(s, path, 0.75)).transpose();
    if (!d.allFinite()) continue;
    l.row(f) = d;
    l.row(g) = -d;
  }
  return l;
}

std::vector<signed char> side_relations(const Skeleton& s, const std::vector<FeatureNode>& features,
                                        const std::vector<int>& partner) {
  const int F = static_cast<int>(features.size());
  std::vector<signed char> r(static_cast<size_t>(F) * F, 0);
  auto partner_of = [&](int f) { return f < static_cast<int>(partner.size()) ? partner[f] : -1; };
  auto put = [&](int a, int b, signed char v) { r[static_cast<size_t>(a) * F + b] = r[static_cast<size_t>(b) * F + a] = v; };
  const Eigen::MatrixX3d l = lateral_directions(s, features, partner);
  // Graph distances from every paired feature (the only ones the geodesic side needs).
  std::vector<Eigen::VectorXd> from(F);
  for (int f = 0; f < F; ++f)
    if (partner_of(f) >= 0) from[f] = skeleton_distances(s, features[f].node);
  for (int a = 0; a < F; ++a)
    for (int b = a + 1; b < F; ++b) {
      const int pa = partner_of(a), pb = partner_of(b);
      if (pa == b) {
        put(a, b, -1);
      } else if (pa >= 0 && pb >= 0) {
        const double n = l.row(a).norm() * l.row(b).norm();
        if (n > 0) put(a, b, sign_if(l.row(a).dot(l.row(b)) / n, kLateralMinCosine));
      } else if (pa >= 0 || pb >= 0) {
        const int paired = pa >= 0 ? a : b, other = pa >= 0 ? b : a, mate = partner_of(paired);
        const Eigen::VectorXd& d = from[paired];
        const double width = d[features[mate].node];
        const double side = (from[mate][features[other].node] - d[features[other].node]) / width;
        if (width > 0) put(a, b, sign_if(side, kGeodesicSideMin));
      }
    }
  close_side_relations(r, F);
  return r;
}

void close_side_relations(std::vector<signed char>& r, int F) {
  if (F <= 0 || r.size() != static_cast<size_t>(F) * F) return;
  std::vector<int> label(F, 0), group(F, -1);
  for (int start = 0; start < F; ++start) {
    if (group[start] >= 0) continue;
    std::vector<int> members{start};
    group[start] = start;
    label[start] = 1;
    bool balanced = true;
    for (size_t k = 0; k < members.size(); ++k) {
      const int a = members[k];
      for (int b = 0; b < F; ++b) {
        const int v = r[static_cast<size_t>(a) * F + b];
        if (v == 0) continue;
        if (group[b] < 0) {
          group[b] = start;
          label[b] = label[a] * v;
          members.push_back(b);
        } else if (label[b] != label[a] * v) {
          balanced = false;
        }
      }
    }
    if (!balanced || members.size() < 3) continue;
    for (int a : members)
      for (int b : members)
        if (a != b) r[static_cast<size_t>(a) * F + b] = static_cast<signed char>(label[a] * label[b]);
  }
}

}  // namespace symcorr
