#pragma once
// Shared test helpers: benchmark-data location, landmark readers, small meshes.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/shapes/procedural.h"

namespace symcorr::test {

/// Directory of the shared benchmark data: $SYMCORR_DATA, else ../shared/data beside the repo.
inline std::string data_dir() {
  if (const char* env = std::getenv("SYMCORR_DATA")) return env;
#ifdef SYMCORR_DEFAULT_DATA_DIR
  return SYMCORR_DEFAULT_DATA_DIR;
#else
  return "../shared/data";
#endif
}

inline bool has_data() { return std::filesystem::exists(data_dir() + "/README.md"); }

/// First integer of each non-empty line (landmark vertex ids of .vts / .pid files, 0-based).
inline std::vector<int> read_landmark_ids(const std::string& path) {
  std::ifstream is(path);
  std::vector<int> ids;
  std::string line;
  while (std::getline(is, line)) {
    std::istringstream ls(line);
    int v;
    if (ls >> v) ids.push_back(v);
  }
  return ids;
}

/// A unique temporary file path under the system temp dir.
inline std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "symcorr_tests";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

/// Write `text` to a temp file and return its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

/// Mirror image of a mesh about the plane `axis` = 0 with the winding reversed (still outward-facing).
inline TriangleMesh mirrored(const TriangleMesh& m, int axis = 0) {
  TriangleMesh r = m;
  r.V.col(axis) = -r.V.col(axis);
  r.F.col(1).swap(r.F.col(2));
  return r;
}

/// The vertex of `m` nearest the mirror image (x → −x) of vertex `v`.
inline int mirror_vertex(const TriangleMesh& m, int v) {
  Eigen::RowVector3d p = m.V.row(v);
  p.x() = -p.x();
  Eigen::Index best = 0;
  (m.V.rowwise() - p).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

/// Of the vertices of `m` more than `margin` off the plane x = 0: how many (first) have their image's
/// x coordinate `image_x(v)` on their own side, and how many were counted (second).
template <class ImageX>
std::pair<int, int> same_side_counts(const TriangleMesh& m, ImageX image_x, double margin = 0.08) {
  int same = 0, counted = 0;
  for (int v = 0; v < m.n_vertices(); ++v) {
    const double x = m.V(v, 0);
    if (std::abs(x) > margin) {
      ++counted;
      same += (x > 0) == (image_x(v) > 0);
    }
  }
  return {same, counted};
}

/// Generated-shape options at a coarse voxel size (0.035: a humanoid of ~2k vertices), for tests
/// that need many shapes or many maps.
inline ShapeOptions coarse_shape() {
  ShapeOptions o;
  o.voxel_size = 0.035;
  return o;
}

}  // namespace symcorr::test
