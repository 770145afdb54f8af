#include "symcorr/core/mesh.h"

#include <Eigen/Geometry>
#include <limits>

namespace symcorr {

double bounding_box_diagonal(const TriangleMesh& mesh) {
  if (mesh.F.rows() == 0) return 0.0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      if (v < 0 || v >= mesh.V.rows()) continue;
      lo = lo.cwiseMin(mesh.V.row(v).transpose());
      hi = hi.cwiseMax(mesh.V.row(v).transpose());
    }
  if (!(hi.array() >= lo.array()).all()) return 0.0;
  return (hi - lo).norm();
}

Eigen::VectorXd face_areas(const TriangleMesh& mesh) {
  Eigen::VectorXd a(mesh.F.rows());
  for (int f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d p0 = mesh.V.row(mesh.F(f, 0)).transpose();
    const Eigen::Vector3d p1 = mesh.V.row(mesh.F(f, 1)).transpose();
    const Eigen::Vector3d p2 = mesh.V.row(mesh.F(f, 2)).transpose();
    a[f] = 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

Eigen::VectorXd vertex_areas(const TriangleMesh& mesh) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(mesh.V.rows());
  for (int f = 0; f < mesh.F.rows(); ++f) {
    const int i0 = mesh.F(f, 0), i1 = mesh.F(f, 1), i2 = mesh.F(f, 2);
    const Eigen::Vector3d p0 = mesh.V.row(i0).transpose();
    const double third = (mesh.V.row(i1).transpose() - p0).cross(mesh.V.row(i2).transpose() - p0).norm() / 6.0;
    a[i0] += third;
    a[i1] += third;
    a[i2] += third;
  }
  return a;
}

double surface_area(const TriangleMesh& mesh) { return face_areas(mesh).sum(); }

}  // namespace symcorr
