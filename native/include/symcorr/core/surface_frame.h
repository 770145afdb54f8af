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

}  // namespace symcorr
