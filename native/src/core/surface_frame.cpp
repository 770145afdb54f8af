#include "symcorr/core/surface_frame.h"

#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>

namespace symcorr {

Eigen::MatrixXd SurfaceFrame::to_local(const Eigen::MatrixXd& V) const {
  return (V.rowwise() - origin) * axes;
}

Eigen::MatrixXd SurfaceFrame::to_world(const Eigen::MatrixXd& L) const {
  return (L * axes.transpose()).rowwise() + origin;
}

SurfaceFrame surface_frame(const TriangleMesh& mesh) {
  SurfaceFrame frame;
  // Faces with a non-finite or zero area do not count.
  Eigen::VectorXd face_area = face_areas(mesh);
  auto corner = [&](int f, int k) -> Eigen::Vector3d { return mesh.V.row(mesh.F(f, k)).transpose(); };
  double area = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (int f = 0; f < mesh.n_faces(); ++f) {
    if (!std::isfinite(face_area[f]) || !(face_area[f] > 0.0)) {
      face_area[f] = 0.0;
      continue;
    }
    area += face_area[f];
    first += face_area[f] * (corner(f, 0) + corner(f, 1) + corner(f, 2)) / 3.0;
  }
  if (!(area > 0.0)) {
    if (mesh.V.rows() > 0) frame.origin = mesh.V.colwise().mean();
    return frame;
  }
  const Eigen::Vector3d o = first / area;
  frame.origin = o.transpose();
  // Exact second moment of each triangle about o: A/12 (a aᵀ + b bᵀ + c cᵀ + s sᵀ), s = a + b + c.
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int f = 0; f < mesh.n_faces(); ++f) {
    if (face_area[f] <= 0.0) continue;
    const Eigen::Vector3d a = corner(f, 0) - o, b = corner(f, 1) - o, c = corner(f, 2) - o;
    const Eigen::Vector3d s = a + b + c;
    C += face_area[f] / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  C /= area;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  Eigen::Matrix3d R;
  for (int k = 0; k < 3; ++k) {
    R.col(k) = eig.eigenvectors().col(2 - k);  // descending moments
    frame.moments[k] = eig.eigenvalues()[2 - k];
  }
  // Third moments along each axis (triangle centroids), normalized by σ³.
  Eigen::Vector3d third = Eigen::Vector3d::Zero();
  for (int f = 0; f < mesh.n_faces(); ++f) {
    if (face_area[f] <= 0.0) continue;
    const Eigen::Vector3d g = (corner(f, 0) + corner(f, 1) + corner(f, 2)) / 3.0 - o;
    for (int k = 0; k < 3; ++k) third[k] += face_area[f] * std::pow(g.dot(R.col(k)), 3);
  }
  // An axis whose third moment vanishes (a mirror-symmetric surface) has no sign of its own. The
  // last such axis takes the sign that makes the frame right-handed; any other one is decided by
  // the first vertex clearly off its centre plane, which keeps the frame the same under rigid
  // motions and scaling (vertex order does not change) though not under a renumbering. With every
  // axis decided and a left-handed result, the least decided axis is turned.
  const double undecided = 1e-9;
  int last_undecided = -1;
  for (int k = 0; k < 3; ++k) {
    third[k] /= area * std::pow(std::max(frame.moments[k], 1e-300), 1.5);
    if (std::abs(third[k]) <= undecided) last_undecided = k;
  }
  for (int k = 0; k < 3; ++k) {
    double sign = third[k];
    if (std::abs(third[k]) <= undecided) {
      if (k == last_undecided) continue;
      const double sigma = std::sqrt(std::max(frame.moments[k], 0.0));
      sign = 0.0;
      for (int v = 0; v < mesh.n_vertices() && sign == 0.0; ++v) {
        const double x = (mesh.V.row(v).transpose() - o).dot(R.col(k));
        if (std::isfinite(x) && std::abs(x) > 1e-3 * sigma) sign = x;
      }
    }
    if (sign < 0.0) R.col(k) = -R.col(k);
    third[k] = std::abs(third[k]);
  }
  if (R.determinant() < 0.0) {
    int turn = last_undecided;
    if (turn < 0) {
      turn = 0;
      for (int k = 1; k < 3; ++k)
        if (third[k] < third[turn]) turn = k;
    }
    R.col(turn) = -R.col(turn);
  }
  frame.axes = R;
  return frame;
}

UnitFrameCopy unit_frame_copy(const TriangleMesh& mesh, double grid) {
  UnitFrameCopy c;
  c.frame = surface_frame(mesh);
  const Eigen::MatrixXd L = c.frame.to_local(mesh.V);
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::RowVector3d hi = -lo;
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(L.row(mesh.F(f, k)));
      hi = hi.cwiseMax(L.row(mesh.F(f, k)));
    }
  const double D = (hi - lo).norm();
  c.mesh = mesh;
  if (!(D > 0.0) || !std::isfinite(D)) return c;
  c.lo = lo;
  c.scale = D;
  c.mesh.V = (((L.rowwise() - lo) / D).array() / grid).round() * grid;
  for (Eigen::Index i = 0; i < c.mesh.V.size(); ++i)
    if (!std::isfinite(c.mesh.V.data()[i])) c.mesh.V.data()[i] = 0.0;  // unreferenced vertices far away
  c.ok = true;
  return c;
}

}  // namespace symcorr
