#include "symcorr/core/point_index.h"

#include <nanoflann.hpp>

#include <cmath>

#include "symcorr/core/exceptions.h"

namespace symcorr {

struct PointIndex::Impl {
  RowMatrixX3d points;
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<RowMatrixX3d, 3, nanoflann::metric_L2_Simple>;
  std::unique_ptr<Tree> tree;
};

PointIndex::PointIndex(const RowMatrixX3d& points) : impl_(std::make_unique<Impl>()) {
  if (points.rows() == 0) throw InvalidInputError("cannot build a point index over no points");
  impl_->points = points;
  impl_->tree = std::make_unique<Impl::Tree>(3, std::cref(impl_->points), 10);
  impl_->tree->index->buildIndex();
}

PointIndex::~PointIndex() = default;

int PointIndex::nearest(const Eigen::Vector3d& q, double* dist) const {
  Eigen::Index idx = 0;
  double d2 = 0;
  impl_->tree->query(q.data(), 1, &idx, &d2);
  if (dist) *dist = std::sqrt(d2);
  return static_cast<int>(idx);
}

int PointIndex::size() const { return static_cast<int>(impl_->points.rows()); }

}  // namespace symcorr
