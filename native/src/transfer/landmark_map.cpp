#include "symcorr/transfer/landmark_map.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "symcorr/core/exceptions.h"
#include "symcorr/geodesics/heat_method.h"

namespace symcorr {
namespace {

using Descriptors = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// #V×k geodesic distances to the landmarks / sqrt(area); unreachable vertices
/// (other components) get a large finite value so they never look close.
Descriptors descriptors(const TriangleMesh& mesh, const std::vector<int>& landmarks) {
  const HeatMethodSolver solver(mesh);
  Eigen::MatrixXd D = solver.distances(landmarks);
  const double scale = std::sqrt(std::max(surface_area(mesh), 1e-300));
  double max_finite = 0.0;
  for (Eigen::Index i = 0; i < D.size(); ++i)
    if (std::isfinite(D.data()[i])) max_finite = std::max(max_finite, D.data()[i]);
  for (Eigen::Index i = 0; i < D.size(); ++i)
    if (!std::isfinite(D.data()[i])) D.data()[i] = 10.0 * max_finite + 1.0;
  return Descriptors(D / scale);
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
std::pair<Descriptors, Descriptors> landmark_descriptors(const TriangleMesh& source, const TriangleMesh& target,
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
  return {descriptors(source, ls), descriptors(target, lt)};
}

}  // namespace

LandmarkMap landmark_vertex_map(const TriangleMesh& source, const TriangleMesh& target,
                                const std::vector<std::pair<int, int>>& pairs, const LandmarkMapOptions& options) {
  const auto [ds, dt] = landmark_descriptors(source, target, pairs, options);
  return nearest_rows(ds, dt);
}

LandmarkMaps landmark_vertex_maps(const TriangleMesh& source, const TriangleMesh& target,
                                  const std::vector<std::pair<int, int>>& pairs, const LandmarkMapOptions& options) {
  const auto [ds, dt] = landmark_descriptors(source, target, pairs, options);
  return {nearest_rows(ds, dt), nearest_rows(dt, ds)};
}

}  // namespace symcorr
