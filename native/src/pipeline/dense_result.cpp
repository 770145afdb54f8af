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

DenseMap dense_map_of_match(const PreparedShape& P, const PreparedShape& Q, const MatchResult& r,
                            const DenseMapOptions& options) {
  const std::vector<std::pair<int, int>> pairs = match_landmarks(P, Q, r);
  if (pairs.size() < 3)
    throw InvalidInputError("a dense map needs at least three matched features with distinct surface vertices (the match has " +
                            std::to_string(pairs.size()) + ")");
  return dense_map(P.mesh, Q.mesh, pairs, options);
}

}  // namespace symcorr
