#pragma once
/// \file point_index.h
/// \brief Nearest-neighbour queries on a fixed 3D point set (nanoflann k-d tree).

#include <memory>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// k-d tree over the rows of a #P×3 matrix. The matrix is copied; the index is immutable.
class PointIndex {
 public:
  /// \throw InvalidInputError when `points` is empty.
  explicit PointIndex(const RowMatrixX3d& points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// Index of the point nearest to `q` (ties: the lower index). `dist` receives the distance.
  int nearest(const Eigen::Vector3d& q, double* dist = nullptr) const;
  int size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace symcorr
