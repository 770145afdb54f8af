#pragma once
/// \file level_set_proxy.h
/// \brief Level-set remeshing: a closed, edge-manifold proxy surface for badly
/// broken input (non-manifold, open with holes, many components,
/// self-intersecting), and iso-surface extraction of sampled scalar fields.
/// \ingroup skeleton
///
/// Pipeline of `level_set_remesh`:
///  1. the non-degenerate input triangles are converted (OpenVDB
///     `meshToVolume`, unsigned distance) into a narrow band of exact
///     distances to the triangle soup; voxel size = `voxel_size_ratio` × the
///     bounding-box diagonal of the referenced vertices;
///  2. the voxels farther than `iso_offset_voxels` × voxel size from the soup
///     are flood-filled from the outside of the box (6-connectivity); the
///     region reached is *exterior*, everything else (the band around the soup
///     and every enclosed cavity) is *solid*. This is independent of face
///     orientation, self-intersections and non-manifold edges;
///  3. the boundary of the solid (the iso-surface distance = offset on the
///     exterior side) is extracted with OpenVDB `volumeToMesh` (adaptivity 0),
///     quads are split along the shorter diagonal (the other one when the
///     shorter would duplicate an existing edge), triangles are oriented
///     outwards (positive signed volume);
///  4. components whose area is below `min_component_area_ratio` × the area of
///     the largest component are dropped; every other component is kept.
///
/// Consequences worth knowing:
///  - the proxy is the input surface dilated by `iso_offset_voxels` voxels
///    (default 0.75 voxel = 0.5 % of the bbox diagonal);
///  - because a segment between two neighbouring voxel centres that crosses
///    the surface always has an end within half a voxel of it, an offset
///    >= 0.5 voxel never lets the flood fill leak through a closed surface:
///    a closed input (even with self-intersections) always becomes a solid;
///  - cracks and holes narrower than about 2 × offset are sealed; a larger
///    hole lets the exterior in, and that part of the surface becomes a thin
///    closed shell (thickness 2 × offset) around the open sheet;
///  - overlapping or interpenetrating components fuse into one; components
///    separated by more than about 2 × offset stay separate; a component
///    enclosed inside another one is absorbed.

#include <Eigen/Core>
#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/core/timer.h"

namespace symcorr {

/// Options of `level_set_remesh`.
struct LevelSetOptions {
  double voxel_size_ratio = 1.0 / 150.0;  ///< voxel size as a fraction of the input bounding-box diagonal
  double iso_offset_voxels = 0.75;        ///< extracted surface = distance to the input of this many voxels (>= 0.5; larger seals larger holes)
  double min_component_area_ratio = 0.01; ///< drop output components with area < this × area of the largest one (0 keeps all)
  long long max_voxels = 100000000;       ///< bound on the voxels of the padded bounding box (1 byte each, plus the sparse VDB grids; capped at 2·10⁹); InvalidInputError beyond
  int n_threads = 0;                      ///< worker threads for OpenVDB (0 = all available cores, 1 = serial)
};

/// Result of `level_set_remesh`.
struct LevelSetProxy {
  TriangleMesh mesh;            ///< closed, edge-manifold, outward-oriented triangle mesh (new vertices; face_polygon = face index)
  int n_components = 0;         ///< face-connected components of `mesh` (after dropping small ones)
  double voxel_size = 0.0;      ///< voxel size used, in mesh units
  int n_dropped_components = 0; ///< components removed by `min_component_area_ratio`
  int n_skipped_faces = 0;      ///< degenerate input faces ignored (repeated index or ~zero area)
  int n_repaired_edges = 0;     ///< quad diagonals switched to avoid creating a non-manifold edge
  StageTimings timings;         ///< wall time of the stages (ms): "input", "distance", "flood_fill", "signed_field", "contour", "components"
};

/// \brief Rebuild `mesh` as the boundary of a voxelized solid (see the file
/// comment for the algorithm and its guarantees).
/// \throw InvalidInputError when the mesh has no faces, a face index out of
///        range, a non-finite coordinate of a referenced vertex, only
///        degenerate faces (e.g. all vertices coincide), an invalid option, or
///        a voxel grid larger than `max_voxels`.
/// \throw TopologyError when no surface could be extracted, or when the
///        extracted surface is not closed and edge-manifold.
LevelSetProxy level_set_remesh(const TriangleMesh& mesh, const LevelSetOptions& opts = {});

/// A scalar field sampled on a regular grid aligned with the world origin:
/// sample (i, j, k) lies at `(first_index + (i, j, k)) * voxel_size`.
/// Negative values are inside, positive outside; samples beyond the grid are
/// treated as outside. Values should be (approximately) signed distances.
struct SampledField {
  Eigen::Vector3i first_index = Eigen::Vector3i::Zero();  ///< integer grid coordinates of sample (0, 0, 0)
  Eigen::Vector3i size = Eigen::Vector3i::Zero();         ///< number of samples along x, y, z
  double voxel_size = 1.0;                                ///< sample spacing (world units)
  std::vector<float> values;                              ///< size.prod() samples, x fastest, then y, then z

  /// Linear index of sample (i, j, k).
  long long index(int i, int j, int k) const {
    return (static_cast<long long>(k) * size.y() + j) * size.x() + i;
  }
};

/// \brief Extract the zero (or `isovalue`) level set of `field` with OpenVDB
/// `volumeToMesh` (adaptivity 0): quads split along the shorter diagonal
/// (unless it would duplicate an edge), triangles oriented outwards (towards
/// values > isovalue), unreferenced vertices removed. The result is closed
/// and, apart from rare voxel-scale pinches, edge-manifold; every component is
/// kept. Returns an empty mesh when the field has no crossing.
/// \throw InvalidInputError when `values` does not match `size` or the voxel size is not positive.
TriangleMesh contour_sampled_field(const SampledField& field, double isovalue = 0.0);

}  // namespace symcorr
