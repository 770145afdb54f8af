#pragma once
/// \file skeleton_json.h
/// \brief The skeleton JSON file format (`symcorr.skeleton/1`, see docs/skeleton_format.md).
/// \ingroup io
///
/// Fixed fields that other tools read:
/// `"nodes": [{"id", "position": [x,y,z], "radius", "kind": "end"|"junction"|"regular"}]`,
/// `"edges": [[i, j], ...]`, `"vertex_node": [node id per input vertex, file order]`.
/// Extra fields: `"format"`, `"mesh"`, `"vertex_count"`, per-node `"component"`,
/// `"joint_edges"` (indices into `edges`), `"stats"`, `"timings_ms"`.

#include <string>

#include "symcorr/core/timer.h"
#include "symcorr/skeleton/skeleton.h"

namespace symcorr {

/// Free-form information stored beside the skeleton.
struct SkeletonFileInfo {
  std::string mesh;        ///< path of the mesh the skeleton belongs to (may be empty)
  StageTimings timings;    ///< stage timings to record (may be empty)
};

/// Serialize to a JSON string (`indent` < 0: compact).
std::string skeleton_to_json(const Skeleton& skel, const SkeletonFileInfo& info = {}, int indent = 1);

/// \brief Parse a skeleton JSON string. Node ids may be any distinct integers;
/// they are renumbered 0..N-1 in file order and edges follow. Kinds are
/// recomputed from the edges (the file's kinds are informative).
/// `vertex_node` may be absent (then empty: call `remap_skeleton_to_mesh`).
/// \throw InvalidInputError with the offending field on malformed content.
Skeleton skeleton_from_json(const std::string& text, SkeletonFileInfo* info = nullptr);

/// Write `skeleton_to_json` to a file. \throw IOError when it cannot be written.
void write_skeleton_json(const std::string& path, const Skeleton& skel, const SkeletonFileInfo& info = {});

/// Read a skeleton JSON file. \throw IOError / InvalidInputError.
Skeleton read_skeleton_json(const std::string& path, SkeletonFileInfo* info = nullptr);

/// \brief Write the skeleton as a Wavefront OBJ polyline (`v` per node, `l` per edge)
/// that any mesh viewer can open. \throw IOError.
void write_skeleton_obj(const std::string& path, const Skeleton& skel);

}  // namespace symcorr
