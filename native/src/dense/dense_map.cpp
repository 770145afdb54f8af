#include "symcorr/dense/dense_map.h"

#include <string>
#include <utility>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/timer.h"
#include "symcorr/transfer/landmark_map.h"

namespace symcorr {

void validate_options(const DenseMapOptions& o) {
  if (o.basis_size < 2) throw InvalidInputError("dense map: basis_size must be at least 2, got " + std::to_string(o.basis_size));
  if (o.start_size < 1 || o.start_size > o.basis_size)
    throw InvalidInputError("dense map: start_size must be in [1, basis_size], got " + std::to_string(o.start_size));
  if (o.step < 1) throw InvalidInputError("dense map: step must be at least 1, got " + std::to_string(o.step));
  if (o.samples < 10) throw InvalidInputError("dense map: samples must be at least 10, got " + std::to_string(o.samples));
}

namespace {

LaplaceBasis basis_of(const TriangleMesh& mesh, int size, const char* which) {
  if (mesh.n_vertices() <= size)
    throw InvalidInputError(std::string("dense map: the ") + which + " mesh has " + std::to_string(mesh.n_vertices()) +
                            " vertices, fewer than basis_size + 1 = " + std::to_string(size + 1));
  LaplaceBasisOptions o;
  o.count = size;
  return laplace_basis(mesh, o);
}

}  // namespace

DenseMap dense_map(const TriangleMesh& source, const TriangleMesh& target, const std::vector<std::pair<int, int>>& pairs,
                   const DenseMapOptions& options) {
  validate_options(options);
  StageTimings timings;
  ScopedStageTimer timer(timings, "bases");
  const LaplaceBasis bs = basis_of(source, options.basis_size, "source");
  const LaplaceBasis bt = basis_of(target, options.basis_size, "target");
  timer.stop();
  DenseMap out = dense_map(source, bs, target, bt, pairs, options);
  timings.merge(out.timings);
  out.timings = std::move(timings);
  return out;
}

DenseMap dense_map(const TriangleMesh& source, const LaplaceBasis& bs, const TriangleMesh& target, const LaplaceBasis& bt,
                   const std::vector<std::pair<int, int>>& pairs, const DenseMapOptions& options) {
  validate_options(options);
  const int K = options.basis_size;
  if (bs.count() < K || bt.count() < K)
    throw InvalidInputError("dense map: a basis has fewer than basis_size = " + std::to_string(K) + " eigenfunctions");
  if (bs.eigenvectors.rows() != source.n_vertices() || bt.eigenvectors.rows() != target.n_vertices())
    throw InvalidInputError("dense map: a basis does not belong to its mesh (row count differs)");
  DenseMap out;
  ScopedStageTimer landmark_timer(out.timings, "landmark_map");
  const LandmarkMaps initial = landmark_vertex_maps(source, target, pairs);
  landmark_timer.stop();

  ScopedStageTimer sample_timer(out.timings, "samples");
  const std::vector<int> ss = farthest_point_samples(source, options.samples);
  const std::vector<int> ts = farthest_point_samples(target, options.samples);
  std::vector<int> init(ts.size());
  for (size_t i = 0; i < ts.size(); ++i) init[i] = initial.to_source.source_vertex[ts[i]];
  sample_timer.stop();

  ScopedStageTimer zoomout_timer(out.timings, "zoomout");
  ZoomOutOptions zo;
  zo.start_size = options.start_size;
  zo.final_size = K;
  zo.step = options.step;
  const ZoomOutResult z = zoomout(bs, ss, bt, ts, init, zo);
  out.functional_map = z.functional_map;
  zoomout_timer.stop();

  ScopedStageTimer projection_timer(out.timings, "projection");
  // The final embedding: source vertices through Cᵀ, target vertices as they are.
  const Eigen::MatrixXd Es = bs.eigenvectors.leftCols(K) * z.functional_map.transpose();
  const Eigen::MatrixXd Et = bt.eigenvectors.leftCols(K);
  const std::vector<int> near_s = nearest_sample(source, ss), near_t = nearest_sample(target, ts);
  std::vector<int> start_t(static_cast<size_t>(source.n_vertices()), -1), start_s(static_cast<size_t>(target.n_vertices()), -1);
  for (size_t v = 0; v < start_t.size(); ++v)
    if (near_s[v] >= 0) start_t[v] = ts[static_cast<size_t>(z.to_target[static_cast<size_t>(near_s[v])])];
  for (size_t v = 0; v < start_s.size(); ++v)
    if (near_t[v] >= 0) start_s[v] = ss[static_cast<size_t>(z.to_source[static_cast<size_t>(near_t[v])])];
  out.to_target = project_to_surface(target, Et, Es, start_t);
  out.to_source = project_to_surface(source, Es, Et, start_s);
  projection_timer.stop();
  return out;
}

}  // namespace symcorr
