#pragma once
/// \file surface_frame.h
/// \brief A rigid frame that belongs to the surface, not to the coordinates it was given in.
/// \ingroup core
///
/// Steps that work on axis-aligned structures (voxel grids, bounding boxes, sorted coordinates,
/// tie-breaks by position) give another answer when the mesh is rotated. Running them in the
/// surface's own frame makes them invariant to rigid motions: the origin is the area-weighted
/// centroid of the surface, the axes are its principal axes (eigenvectors of the area-weighted
/// second moment, largest first), each axis points where the surface's third moment along it is
/// positive, and the frame is made right-handed by turning the axis whose third moment is least
/// decided. An axis of a mirror-symmetric surface has no third moment: the first vertex off its
/// centre plane gives its sign. A rotated, moved or scaled copy of a mesh therefore gets the same
/// coordinates in its frame, up to rounding — except for surfaces with two equal principal
/// moments, whose axes in that plane the surface does not define.

#include <Eigen/Core>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// `local = (world − origin) · axes` (row vectors); `world = local · axesᵀ + origin`.
struct SurfaceFrame {
  Eigen::RowVector3d origin = Eigen::RowVector3d::Zero();  ///< area-weighted centroid
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();      ///< columns: principal axes, det = +1
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();       ///< second moments along the axes (descending)

  /// Rows of `V` in the frame.
  Eigen::MatrixXd to_local(const Eigen::MatrixXd& V) const;
  /// Rows of `L` (frame coordinates) back in the world.
  Eigen::MatrixXd to_world(const Eigen::MatrixXd& L) const;
};

/// \brief The frame of `mesh`'s surface (see the file comment). Faces with non-finite or zero
/// area do not count; a mesh without area gets the identity frame at the vertices' mean.
SurfaceFrame surface_frame(const TriangleMesh& mesh);

/// A mesh in its surface frame, in bounding-box units, snapped to a grid: the working copy of the
/// steps that must not depend on where the mesh stands (`extract_skeleton`, the frame-free
/// decimation). `local = (frame.to_local(world) − lo) / scale`.
struct UnitFrameCopy {
  TriangleMesh mesh;                                  ///< the copy (same vertices and faces)
  SurfaceFrame frame;                                 ///< the input surface's frame
  Eigen::RowVector3d lo = Eigen::RowVector3d::Zero(); ///< lower corner of the faces' box in the frame
  double scale = 1.0;                                 ///< that box's diagonal
  bool ok = false;                                    ///< false when the box is empty or not finite
  /// Rows of copy coordinates back in the input's world.
  Eigen::MatrixXd to_world(const Eigen::MatrixXd& unit) const {
    return frame.to_world((unit * scale).rowwise() + lo);
  }
};

/// \brief The copy of `mesh` in its surface frame, (L − lo) / diagonal of the faces' bounding box,
/// snapped to multiples of `grid` (rotated, moved and scaled copies of a mesh give the same copy,
/// but for coordinates on a grid boundary). Unreferenced non-finite vertices become 0.
UnitFrameCopy unit_frame_copy(const TriangleMesh& mesh, double grid = 1.0 / (1 << 20));

}  // namespace symcorr
