#include "symcorr/transfer/landmark_map.h"

#include <Eigen/Geometry>
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/topology.h"
#include "symcorr/geodesics/heat_method.h"

namespace symcorr {
namespace {

using Descriptors = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Weight of the orientation columns (see landmark_map.h), per unit of sin, relative to geodesic
/// distances in sqrt(area) units, before the sqrt(k / P) balance of the two blocks. On the tuning
/// pairs SCAPE 000 → 001 and 000 → 002 every weight from 0.05 to 0.2 halves the map's share of
/// points beyond 0.1·sqrt(area); 0.1 is the middle of that range.
constexpr double kOrientationWeight = 0.1;

/// #V×k geodesic distances to the landmarks / sqrt(area); unreachable vertices
/// (other components) get a large finite value so they never look close.
Eigen::MatrixXd landmark_distances(const HeatMethodSolver& solver, const TriangleMesh& mesh, const std::vector<int>& landmarks) {
  Eigen::MatrixXd D = solver.distances(landmarks);
  const double scale = std::sqrt(std::max(surface_area(mesh), 1e-300));
  double max_finite = 0.0;
  for (Eigen::Index i = 0; i < D.size(); ++i)
    if (std::isfinite(D.data()[i])) max_finite = std::max(max_finite, D.data()[i]);
  for (Eigen::Index i = 0; i < D.size(); ++i)
    if (!std::isfinite(D.data()[i])) D.data()[i] = 10.0 * max_finite + 1.0;
  return D / scale;
}

/// +1 per face whose component encloses a positive signed volume (outward winding), −1 otherwise.
std::vector<double> outward_sign(const TriangleMesh& mesh) {
  const FaceComponents comps = face_components(mesh);
  std::vector<Eigen::Vector3d> centre(static_cast<size_t>(comps.count), Eigen::Vector3d::Zero());
  std::vector<int> count(static_cast<size_t>(comps.count), 0);
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (comps.vertex_component[v] >= 0) {
      centre[comps.vertex_component[v]] += mesh.V.row(v).transpose();
      ++count[comps.vertex_component[v]];
    }
  for (int c = 0; c < comps.count; ++c) centre[c] /= std::max(count[c], 1);
  std::vector<double> volume(static_cast<size_t>(comps.count), 0.0);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int c = comps.vertex_component[mesh.F(f, 0)];
    if (c < 0) continue;
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose() - centre[c];
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1)).transpose() - centre[c];
    const Eigen::Vector3d d = mesh.V.row(mesh.F(f, 2)).transpose() - centre[c];
    volume[c] += a.dot(b.cross(d));
  }
  std::vector<double> sign(static_cast<size_t>(mesh.n_faces()), 1.0);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int c = comps.vertex_component[mesh.F(f, 0)];
    if (c >= 0 && volume[c] < 0.0) sign[f] = -1.0;
  }
  return sign;
}

/// #V×P orientation columns: for each landmark pair (i, j), the outward normal's component of
/// ĝ_i × ĝ_j (unit gradients of the distances to landmarks i and j), per face, averaged over a
/// vertex's faces with area weights.
Eigen::MatrixXd orientation_columns(const HeatMethodSolver& solver, const TriangleMesh& mesh, const Eigen::MatrixXd& D,
                                    const std::vector<std::pair<int, int>>& partners) {
  const Eigen::MatrixX3d N = solver.face_normals();
  const Eigen::VectorXd area = face_areas(mesh);
  const std::vector<double> sign = outward_sign(mesh);
  std::vector<Eigen::MatrixX3d> grad(static_cast<size_t>(D.cols()));
  for (Eigen::Index c = 0; c < D.cols(); ++c) {
    grad[c] = solver.face_gradients(D.col(c));
    grad[c].rowwise().normalize();
  }
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(mesh.n_vertices(), static_cast<Eigen::Index>(partners.size()));
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(mesh.n_vertices());
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) weight[mesh.F(f, k)] += area[f];
  for (size_t p = 0; p < partners.size(); ++p) {
    const Eigen::MatrixX3d& gi = grad[partners[p].first];
    const Eigen::MatrixX3d& gj = grad[partners[p].second];
    for (int f = 0; f < mesh.n_faces(); ++f) {
      if (!gi.row(f).allFinite() || !gj.row(f).allFinite()) continue;  // zero gradients normalise to NaN
      const double s = sign[f] * area[f] * N.row(f).dot(gi.row(f).cross(gj.row(f)));
      for (int k = 0; k < 3; ++k) out(mesh.F(f, k), static_cast<Eigen::Index>(p)) += s;
    }
  }
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (weight[v] > 0.0) out.row(v) /= weight[v];
  return out;
}

/// Each landmark with the landmark farthest from it by the sum of its distances on both meshes
/// (so that swapping source and target gives the same pairs; ties to the lower index), as
/// unordered, distinct pairs.
std::vector<std::pair<int, int>> farthest_partners(const Eigen::MatrixXd& Ds, const std::vector<int>& ls,
                                                   const Eigen::MatrixXd& Dt, const std::vector<int>& lt) {
  std::set<std::pair<int, int>> pairs;
  const int k = static_cast<int>(ls.size());
  for (int i = 0; i < k; ++i) {
    int far = -1;
    double best = -1.0;
    for (int j = 0; j < k; ++j) {
      const double d = Ds(ls[i], j) + Dt(lt[i], j);
      if (j != i && d > best) {
        best = d;
        far = j;
      }
    }
    if (far >= 0) pairs.insert({std::min(i, far), std::max(i, far)});
  }
  return {pairs.begin(), pairs.end()};
}

/// Descriptor rows of both meshes: the distance block, then the weighted orientation block.
std::pair<Descriptors, Descriptors> descriptors(const TriangleMesh& source, const HeatMethodSolver& solver_s,
                                                const std::vector<int>& ls, const TriangleMesh& target,
                                                const HeatMethodSolver& solver_t, const std::vector<int>& lt) {
  const Eigen::MatrixXd Ds = landmark_distances(solver_s, source, ls);
  const Eigen::MatrixXd Dt = landmark_distances(solver_t, target, lt);
  const std::vector<std::pair<int, int>> partners = farthest_partners(Ds, ls, Dt, lt);
  const int k = static_cast<int>(ls.size()), P = static_cast<int>(partners.size());
  Descriptors out_s(source.n_vertices(), k + P), out_t(target.n_vertices(), k + P);
  out_s.leftCols(k) = Ds;
  out_t.leftCols(k) = Dt;
  if (P > 0) {
    const double w = kOrientationWeight * std::sqrt(static_cast<double>(k) / P);
    out_s.rightCols(P) = w * orientation_columns(solver_s, source, Ds, partners);
    out_t.rightCols(P) = w * orientation_columns(solver_t, target, Dt, partners);
  }
  return {std::move(out_s), std::move(out_t)};
}

}  // namespace

namespace {

using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Descriptors, -1, nanoflann::metric_L2_Simple>;

/// For every row of `query`, the nearest row of `data` and its distance.
LandmarkMap nearest_rows(const Descriptors& data, const Descriptors& query) {
  const Tree tree(static_cast<int>(data.cols()), std::cref(data), 16);
  LandmarkMap out;
  out.source_vertex.resize(query.rows());
  out.residual.resize(query.rows());
  std::vector<double> q(query.cols());
  for (Eigen::Index v = 0; v < query.rows(); ++v) {
    for (Eigen::Index c = 0; c < query.cols(); ++c) q[c] = query(v, c);
    Eigen::Index index = 0;
    double d2 = 0.0;
    tree.query(q.data(), 1, &index, &d2);
    out.source_vertex[v] = static_cast<int>(index);
    out.residual[v] = std::sqrt(std::max(d2, 0.0));
  }
  return out;
}

/// Descriptor tables of both meshes from checked, de-duplicated landmark pairs.
std::pair<Descriptors, Descriptors> landmark_descriptors(const TriangleMesh& source, const HeatMethodSolver* solver_s,
                                                         const TriangleMesh& target, const HeatMethodSolver* solver_t,
                                                         const std::vector<std::pair<int, int>>& pairs,
                                                         const LandmarkMapOptions& options) {
  std::vector<int> ls, lt;
  std::set<std::pair<int, int>> seen;
  for (const auto& [s, t] : pairs) {
    if (s < 0 || s >= source.V.rows())
      throw InvalidInputError("landmark source vertex " + std::to_string(s) + " out of range (" +
                              std::to_string(source.V.rows()) + " vertices)");
    if (t < 0 || t >= target.V.rows())
      throw InvalidInputError("landmark target vertex " + std::to_string(t) + " out of range (" +
                              std::to_string(target.V.rows()) + " vertices)");
    if (seen.insert({s, t}).second) {
      ls.push_back(s);
      lt.push_back(t);
    }
  }
  if (static_cast<int>(ls.size()) < options.min_landmarks)
    throw InvalidInputError("a dense map needs at least " + std::to_string(options.min_landmarks) +
                            " landmark pairs (got " + std::to_string(ls.size()) + ")");
  if (solver_s && solver_t) return descriptors(source, *solver_s, ls, target, *solver_t, lt);
  const HeatMethodSolver own_s(source), own_t(target);
  return descriptors(source, own_s, ls, target, own_t, lt);
}

}  // namespace

LandmarkMap landmark_vertex_map(const TriangleMesh& source, const TriangleMesh& target,
                                const std::vector<std::pair<int, int>>& pairs, const LandmarkMapOptions& options) {
  const auto [ds, dt] = landmark_descriptors(source, nullptr, target, nullptr, pairs, options);
  return nearest_rows(ds, dt);
}

LandmarkMaps landmark_vertex_maps(const TriangleMesh& source, const TriangleMesh& target,
                                  const std::vector<std::pair<int, int>>& pairs, const LandmarkMapOptions& options) {
  const auto [ds, dt] = landmark_descriptors(source, nullptr, target, nullptr, pairs, options);
  return {nearest_rows(ds, dt), nearest_rows(dt, ds)};
}

LandmarkMaps landmark_vertex_maps(const TriangleMesh& source, const HeatMethodSolver& source_solver,
                                  const TriangleMesh& target, const HeatMethodSolver& target_solver,
                                  const std::vector<std::pair<int, int>>& pairs, const LandmarkMapOptions& options) {
  const auto [ds, dt] = landmark_descriptors(source, &source_solver, target, &target_solver, pairs, options);
  return {nearest_rows(ds, dt), nearest_rows(dt, ds)};
}

}  // namespace symcorr
