#include "symcorr/dense/dense_map.h"

#include <cmath>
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
  if (!(o.anchor_share >= 0.0) || !std::isfinite(o.anchor_share))
    throw InvalidInputError("dense map: anchor_share must be a finite number >= 0");
  if (o.samples < 10) throw InvalidInputError("dense map: samples must be at least 10, got " + std::to_string(o.samples));
}

DenseMap dense_map(const TriangleMesh& source, const TriangleMesh& target, const std::vector<std::pair<int, int>>& pairs,
                   const DenseMapOptions& options, const std::vector<bool>& source_region,
                   const std::vector<bool>& target_region) {
  validate_options(options);
  StageTimings timings;
  ScopedStageTimer timer(timings, "shapes");
  DenseShapeOptions so;
  so.basis_size = options.basis_size;
  so.proxy_vertices = options.proxy_vertices;
  const DenseShape s = prepare_dense_shape(source, so);
  const DenseShape t = prepare_dense_shape(target, so);
  timer.stop();
  DenseMap out = dense_map(source, s, target, t, pairs, options, source_region, target_region);
  timings.merge(out.timings);
  out.timings = std::move(timings);
  return out;
}

namespace {

/// Proxy-vertex flags of a mesh-vertex region (a proxy vertex stands for its mesh vertex).
std::vector<bool> proxy_region(const DenseShape& shape, const std::vector<bool>& region) {
  if (region.empty()) return {};
  std::vector<bool> out(shape.mesh_vertex.size(), false);
  for (size_t p = 0; p < out.size(); ++p) out[p] = shape.mesh_vertex[p] >= 0 && region[shape.mesh_vertex[p]];
  return out;
}

/// Drop the images of vertices outside `from` and images landing outside `onto`.
void restrict_map(SurfaceMap& map, const std::vector<bool>& from, const std::vector<bool>& onto) {
  for (size_t v = 0; v < map.vertex.size(); ++v) {
    const bool outside = (!from.empty() && !from[v]) || (!onto.empty() && map.vertex[v] >= 0 && !onto[map.vertex[v]]);
    if (!outside) continue;
    map.vertex[v] = map.face[v] = -1;
    map.barycentric.row(static_cast<Eigen::Index>(v)).setZero();
  }
}

}  // namespace

DenseMap dense_map(const TriangleMesh& source, const DenseShape& s, const TriangleMesh& target, const DenseShape& t,
                   const std::vector<std::pair<int, int>>& pairs, const DenseMapOptions& options,
                   const std::vector<bool>& source_region, const std::vector<bool>& target_region) {
  validate_options(options);
  const int K = options.basis_size;
  if (s.basis.count() < K || t.basis.count() < K)
    throw InvalidInputError("dense map: a basis has fewer than basis_size = " + std::to_string(K) + " eigenfunctions");
  if (static_cast<int>(s.proxy_vertex.size()) != source.n_vertices() ||
      static_cast<int>(t.proxy_vertex.size()) != target.n_vertices())
    throw InvalidInputError("dense map: a prepared shape does not belong to its mesh (vertex count differs)");
  for (const auto& [a, b] : pairs)
    if (a < 0 || a >= source.n_vertices() || b < 0 || b >= target.n_vertices())
      throw InvalidInputError("dense map: landmark pair (" + std::to_string(a) + ", " + std::to_string(b) + ") is out of range");
  if ((!source_region.empty() && static_cast<int>(source_region.size()) != source.n_vertices()) ||
      (!target_region.empty() && static_cast<int>(target_region.size()) != target.n_vertices()))
    throw InvalidInputError("dense map: a region needs one flag per vertex of its mesh");
  DenseMap out;
  // 1. The landmark map between the proxies: the correspondence's decisions at low resolution.
  ScopedStageTimer landmark_timer(out.timings, "landmark_map");
  std::vector<std::pair<int, int>> proxy_pairs;
  for (const auto& [a, b] : pairs)
    if (s.proxy_vertex[a] >= 0 && t.proxy_vertex[b] >= 0) proxy_pairs.push_back({s.proxy_vertex[a], t.proxy_vertex[b]});
  const LandmarkMaps initial = s.solver && t.solver
                                   ? landmark_vertex_maps(s.proxy, *s.solver, t.proxy, *t.solver, proxy_pairs)
                                   : landmark_vertex_maps(s.proxy, t.proxy, proxy_pairs);
  landmark_timer.stop();

  // 2. ZoomOut on samples of the proxies.
  ScopedStageTimer zoomout_timer(out.timings, "zoomout");
  const std::vector<int> ss = farthest_point_samples(s.proxy, options.samples, proxy_region(s, source_region));
  const std::vector<int> ts = farthest_point_samples(t.proxy, options.samples, proxy_region(t, target_region));
  if (ss.empty() || ts.empty()) throw InvalidInputError("dense map: a region holds no vertex of a face");
  std::vector<int> init(ts.size());
  for (size_t i = 0; i < ts.size(); ++i) init[i] = initial.to_source.source_vertex[ts[i]];
  ZoomOutOptions zo;
  zo.start_size = options.start_size;
  zo.final_size = K;
  zo.step = options.step;
  zo.anchor_share = options.anchor_share;
  const ZoomOutResult z = zoomout(s.basis, ss, t.basis, ts, init, zo, proxy_pairs);
  out.functional_map = z.functional_map;
  zoomout_timer.stop();

  // 3. Every full vertex onto the other full surface: source vertices through Cᵀ, target
  // vertices as they are; each search starts at the image of the vertex's nearest sample.
  ScopedStageTimer projection_timer(out.timings, "projection");
  // Memory: the embeddings are #V × K doubles per shape (0.8 kB a vertex at K = 100); the target's
  // is its basis itself, not a copy.
  const Eigen::MatrixXd Es = s.mesh_basis.leftCols(K) * z.functional_map.transpose();
  const Eigen::Ref<const Eigen::MatrixXd> Et = t.mesh_basis.leftCols(K);
  const std::vector<int> near_s = nearest_sample(s.proxy, ss), near_t = nearest_sample(t.proxy, ts);
  std::vector<int> start_t(static_cast<size_t>(source.n_vertices()), -1), start_s(static_cast<size_t>(target.n_vertices()), -1);
  for (int v = 0; v < source.n_vertices(); ++v) {
    const int p = s.proxy_vertex[v];
    if (p >= 0 && near_s[p] >= 0) start_t[v] = t.mesh_vertex[ts[z.to_target[near_s[p]]]];
  }
  for (int v = 0; v < target.n_vertices(); ++v) {
    const int p = t.proxy_vertex[v];
    if (p >= 0 && near_t[p] >= 0) start_s[v] = s.mesh_vertex[ss[z.to_source[near_t[p]]]];
  }
  out.to_target = project_to_surface(target, Et, Es, start_t);
  out.to_source = project_to_surface(source, Es, Et, start_s);
  restrict_map(out.to_target, source_region, target_region);
  restrict_map(out.to_source, target_region, source_region);
  projection_timer.stop();
  return out;
}

}  // namespace symcorr
