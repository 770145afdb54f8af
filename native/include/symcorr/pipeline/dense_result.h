#pragma once
/// \file dense_result.h
/// \brief The dense surface map of a match result (dense/dense_map.h from its matched features).
/// \ingroup pipeline
#include <utility>
#include <vector>

#include "symcorr/dense/dense_map.h"
#include "symcorr/pipeline/match.h"

namespace symcorr {

/// The match's landmark pairs: (source surface vertex, target surface vertex) of every matched
/// feature pair, distinct, in match order.
std::vector<std::pair<int, int>> match_landmarks(const PreparedShape& source, const PreparedShape& target,
                                                 const MatchResult& result);

/// \brief `dense_map` of the two prepared shapes' meshes from `match_landmarks`.
/// \throw InvalidInputError when the match has fewer than three distinct landmark pairs (no map
///        can be placed), or as `dense_map`.
DenseMap dense_map_of_match(const PreparedShape& source, const PreparedShape& target, const MatchResult& result,
                            const DenseMapOptions& options = {});

}  // namespace symcorr
