#pragma once
/// \file dense_map.h
/// \brief The dense surface map of a correspondence: every vertex of each shape mapped to a point
/// (face + barycentric coordinates) of the other, refined from the matched features.
/// \ingroup dense
///
/// 1. The landmark map (transfer/landmark_map.h) gives every vertex an image from its geodesic
///    distances to the matched features' surface vertices; it carries the correspondence's
///    decisions (which limb is which, left and right) but is coarse.
/// 2. ZoomOut (zoomout.h) turns it into a functional map in the Laplace–Beltrami bases
///    (laplace_basis.h) of both shapes, `basis_size` eigenfunctions, on farthest-point samples.
///    Steps 1 and 2 run on each shape's proxy (dense_shape.h: the mesh, or its decimated copy
///    above `proxy_vertices` vertices).
/// 3. Every vertex of each full mesh is projected onto the other full surface through the final
///    embedding (surface_map.h), starting from the image of its nearest sample.
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "symcorr/core/mesh.h"
#include "symcorr/core/timer.h"
#include "symcorr/dense/dense_shape.h"
#include "symcorr/dense/laplace_basis.h"
#include "symcorr/dense/surface_map.h"
#include "symcorr/dense/zoomout.h"

namespace symcorr {

/// Options of `dense_map`.
struct DenseMapOptions {
  int basis_size = 100;  ///< eigenfunctions per shape (ZoomOut's final size); ≥ 2
  int start_size = 20;   ///< ZoomOut's first size; 1 ≤ start_size ≤ basis_size
  int step = 5;          ///< ZoomOut's size increment; ≥ 1
  int samples = 1500;    ///< farthest-point samples per shape for the ZoomOut rounds; ≥ 10
  double anchor_share = 0.25; ///< weight of the matched features in ZoomOut's fits (ZoomOutOptions::anchor_share)
  int proxy_vertices = 10000;  ///< proxy size of `prepare_dense_shape` (overload without prepared shapes)
};

/// The dense map in both directions and what it was made from.
struct DenseMap {
  SurfaceMap to_target;             ///< per source vertex: its point on the target
  SurfaceMap to_source;             ///< per target vertex: its point on the source
  Eigen::MatrixXd functional_map;   ///< basis_size², source coefficients → target coefficients
  StageTimings timings;             ///< per step (bases, landmark_map, samples, zoomout, projection), ms
};

/// \brief Check the options' ranges. \throw InvalidInputError naming the option.
void validate_options(const DenseMapOptions& options);

/// \brief The dense map of a correspondence given as landmark pairs (source vertex, target vertex).
/// Prepares both shapes (`prepare_dense_shape`); use the overload below to reuse them across pairs
/// or to restrict the map to regions.
/// \throw InvalidInputError for fewer than three distinct pairs, vertices out of range, meshes
///        with fewer vertices than `basis_size`, bad options; SolverError when a basis fails.
/// `source_region` / `target_region` as in the overload below.
DenseMap dense_map(const TriangleMesh& source, const TriangleMesh& target,
                   const std::vector<std::pair<int, int>>& pairs, const DenseMapOptions& options = {},
                   const std::vector<bool>& source_region = {}, const std::vector<bool>& target_region = {});

/// \brief `dense_map` with prepared shapes (`prepare_dense_shape` of each mesh, bases of at
/// least `basis_size` eigenfunctions), reusable across pairs.
///
/// `source_region` / `target_region` (#V flags, empty = every vertex) restrict the map to the
/// parts of each surface that have a counterpart (for a partial match): ZoomOut samples only
/// them, a vertex outside its region gets no image (-1), and neither does a vertex whose image
/// falls outside the other shape's region.
DenseMap dense_map(const TriangleMesh& source, const DenseShape& source_shape, const TriangleMesh& target,
                   const DenseShape& target_shape, const std::vector<std::pair<int, int>>& pairs,
                   const DenseMapOptions& options = {}, const std::vector<bool>& source_region = {},
                   const std::vector<bool>& target_region = {});

}  // namespace symcorr
