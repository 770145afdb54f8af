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

/// \brief The vertices of `shape` that have a counterpart in a partial match: those whose skeleton
/// node lies in a sub-skeleton (diagnosis: the parts left when the weak connecters are cut) that
/// holds a matched feature of that shape. A prop held by a figure, or a second figure, is a part
/// of its own with no matched feature; its vertices get no image in the dense map.
/// @param source_side  whether `shape` is the match's source (else its target)
std::vector<bool> matched_region(const PreparedShape& shape, const MatchResult& result, bool source_side);

/// \brief `dense_map` of the two prepared shapes' meshes from `match_landmarks`, restricted to
/// both shapes' `matched_region`.
/// \throw InvalidInputError when the match has fewer than three distinct landmark pairs (no map
///        can be placed), or as `dense_map`.
DenseMap dense_map_of_match(const PreparedShape& source, const PreparedShape& target, const MatchResult& result,
                            const DenseMapOptions& options = {});

/// \brief `dense_map_of_match` with the two meshes' dense shapes already prepared
/// (`prepare_dense_shape` of `source.mesh` and `target.mesh`), e.g. kept across a batch.
DenseMap dense_map_of_match(const PreparedShape& source, const DenseShape& source_dense, const PreparedShape& target,
                            const DenseShape& target_dense, const MatchResult& result,
                            const DenseMapOptions& options = {});

}  // namespace symcorr
