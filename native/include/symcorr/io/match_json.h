#pragma once
/// \file match_json.h
/// \brief The match result JSON format `symcorr.match/1` (docs/match_format.md).
/// \ingroup io

#include <string>

#include "symcorr/dense/dense_map.h"
#include "symcorr/pipeline/match.h"

namespace symcorr {

/// Serialize a match: `{"format", "source": {...}, "target": {...}, "matches", "timings_ms", "stats", ...}`.
/// `source_mesh` / `target_mesh` are the labels written as "mesh". With `dense`, the result also
/// holds "vertex_map": for each source vertex in file order `[face, b0, b1, b2]` (its point on the
/// target: face index and barycentric weights of the face's corners) or null (no image), and
/// "dense_timings_ms"; `dense_unavailable` (when not empty) writes "vertex_map": null and that
/// message instead.
std::string match_to_json(const PreparedShape& source, const PreparedShape& target, const MatchResult& result,
                          const std::string& source_mesh, const std::string& target_mesh, const std::string& mode,
                          int indent = 1, const DenseMap* dense = nullptr, const std::string& dense_unavailable = "");

/// Write `match_to_json` to `path`. \throw IOError.
void write_match_json(const std::string& path, const std::string& json_text);

}  // namespace symcorr
