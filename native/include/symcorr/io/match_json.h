#pragma once
/// \file match_json.h
/// \brief The match result JSON format `symcorr.match/1` (docs/match_format.md).
/// \ingroup io

#include <string>

#include "symcorr/pipeline/match.h"

namespace symcorr {

/// Serialize a match: `{"format", "source": {...}, "target": {...}, "matches", "timings_ms", "stats", ...}`.
/// `source_mesh` / `target_mesh` are the labels written as "mesh".
std::string match_to_json(const PreparedShape& source, const PreparedShape& target, const MatchResult& result,
                          const std::string& source_mesh, const std::string& target_mesh, const std::string& mode,
                          int indent = 1);

/// Write `match_to_json` to `path`. \throw IOError.
void write_match_json(const std::string& path, const std::string& json_text);

}  // namespace symcorr
