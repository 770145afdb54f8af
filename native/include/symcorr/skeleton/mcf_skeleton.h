#pragma once
/// \file mcf_skeleton.h
/// \brief Mean-curvature-flow skeletonization (CGAL) of a closed proxy mesh.
/// \ingroup skeleton
///
/// The only place of the project that includes CGAL's skeletonization
/// package (GPL); everything else sees plain arrays.

#include <array>
#include <functional>
#include <vector>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// Parameters of `CGAL::Mean_curvature_flow_skeletonization`, with CGAL's defaults.
struct McfOptions {
  double max_triangle_angle_deg = 110.0;           ///< split edges whose opposite angles both exceed this (degrees)
  double min_edge_length_ratio = 0.002;            ///< collapse edges shorter than this × bbox diagonal
  double quality_speed_tradeoff = 0.1;             ///< w_H: lower converges faster, worse skeleton
  bool is_medially_centered = true;                ///< pull towards Voronoi poles (needs a 3D Delaunay)
  double medially_centered_speed_tradeoff = 0.2;   ///< w_M: higher is more medial, slower
  double area_variation_factor = 1e-4;             ///< stop when the relative area change falls below this
  int max_iterations = 500;                        ///< hard iteration cap of the contraction
};

/// Skeleton as CGAL returns it, before clean-up.
struct RawSkeleton {
  RowMatrixX3d positions;                        ///< #N×3 node positions
  std::vector<std::array<int, 2>> edges;         ///< undirected edges
  std::vector<std::vector<int>> node_vertices;   ///< #N proxy-mesh vertices contracted into each node (may be empty)
};

/// \brief Skeletonize a closed, single-component, manifold triangle mesh.
/// The contraction runs iteration by iteration (the same steps as CGAL's
/// `contract_until_convergence`); after each iteration `progress`, when set,
/// receives an estimate in [0, 1]: the larger of iterations / `max_iterations`
/// and the progress of log(area change) from the first iteration's change to the
/// convergence threshold (`area_variation_factor`). The values increase strictly.
/// An exception thrown by `progress` stops the contraction and is rethrown unchanged.
/// \pre `mesh` is closed, edge-manifold, consistently oriented, one component.
/// \throw TopologyError when the precondition does not hold (checked: CGAL
/// itself would crash), SolverError when CGAL fails.
RawSkeleton mean_curvature_skeleton(const TriangleMesh& mesh, const McfOptions& options = {},
                                    const std::function<void(double)>& progress = {});

}  // namespace symcorr
