#include "symcorr/pipeline/dense_result.h"

#include <set>
#include <string>

#include "symcorr/core/exceptions.h"

namespace symcorr {

std::vector<std::pair<int, int>> match_landmarks(const PreparedShape& P, const PreparedShape& Q, const MatchResult& r) {
  std::vector<std::pair<int, int>> pairs;
  std::set<std::pair<int, int>> seen;
  for (const FeatureMatch& m : r.matches) {
    const std::pair<int, int> p{P.features.at(m.source).surface_vertex, Q.features.at(m.target).surface_vertex};
    if (p.first >= 0 && p.second >= 0 && seen.insert(p).second) pairs.push_back(p);
  }
  return pairs;
}

std::vector<bool> matched_region(const PreparedShape& S, const MatchResult& r, bool source_side) {
  const std::vector<int>& node_part = S.structure.part;
  std::set<int> parts;
  for (const FeatureMatch& m : r.matches) {
    const int node = S.features.at(source_side ? m.source : m.target).node;
    if (node >= 0 && node < static_cast<int>(node_part.size())) parts.insert(node_part[node]);
  }
  const int nv = S.mesh.n_vertices();
  std::vector<bool> region(static_cast<size_t>(nv), node_part.empty());  // no diagnosis: everything
  if (node_part.empty()) return region;
  const std::vector<int>& vertex_node = S.skeleton.vertex_node;
  for (int v = 0; v < nv && v < static_cast<int>(vertex_node.size()); ++v) {
    const int node = vertex_node[v];
    region[v] = node >= 0 && node < static_cast<int>(node_part.size()) && parts.count(node_part[node]) > 0;
  }
  return region;
}

namespace {

std::vector<std::pair<int, int>> checked_landmarks(const PreparedShape& P, const PreparedShape& Q, const MatchResult& r) {
  std::vector<std::pair<int, int>> pairs = match_landmarks(P, Q, r);
  if (pairs.size() < 3)
    throw InvalidInputError("a dense map needs at least three matched features with distinct surface vertices (the match has " +
                            std::to_string(pairs.size()) + ")");
  return pairs;
}

}  // namespace

DenseMap dense_map_of_match(const PreparedShape& P, const PreparedShape& Q, const MatchResult& r,
                            const DenseMapOptions& options) {
  return dense_map(P.mesh, Q.mesh, checked_landmarks(P, Q, r), options, matched_region(P, r, true),
                   matched_region(Q, r, false));
}

DenseMap dense_map_of_match(const PreparedShape& P, const DenseShape& S, const PreparedShape& Q, const DenseShape& T,
                            const MatchResult& r, const DenseMapOptions& options) {
  return dense_map(P.mesh, S, Q.mesh, T, checked_landmarks(P, Q, r), options, matched_region(P, r, true),
                   matched_region(Q, r, false));
}

}  // namespace symcorr
