#pragma once
/// \file dense_shape.h
/// \brief The per-shape data of the dense map: a controlled-resolution proxy of the surface, its
/// Laplace–Beltrami basis, and that basis carried to every vertex of the full mesh.
/// \ingroup dense
///
/// The eigenproblem and the ZoomOut rounds cost grows faster than linearly with the vertex count,
/// while the low-frequency eigenfunctions they use are smooth at the scale of a few percent of the
/// shape. So a mesh with more than `proxy_vertices` vertices is decimated (quadric edge collapses,
/// `decimate_tracked_frame_free`, which keeps input vertices at their positions) and the basis is
/// computed on that proxy; every full vertex then takes the basis values of its closest point on
/// the proxy near the vertex it was collapsed into (barycentric interpolation). A non-manifold
/// mesh, which the decimation refuses, is its own proxy.
#include <memory>
#include <vector>

#include "symcorr/core/mesh.h"
#include "symcorr/dense/laplace_basis.h"
#include "symcorr/dense/surface_map.h"
#include "symcorr/geodesics/heat_method.h"

namespace symcorr {

/// Options of `prepare_dense_shape`.
struct DenseShapeOptions {
  int basis_size = 100;        ///< eigenfunctions; ≥ 2, fewer than the proxy's vertices
  int proxy_vertices = 10000;  ///< decimate meshes with more vertices to about this many; ≥ 500
};

/// A shape ready for `dense_map`.
struct DenseShape {
  TriangleMesh proxy;                 ///< the mesh itself, or its decimated copy
  std::vector<int> proxy_vertex;      ///< #V: proxy vertex each mesh vertex was collapsed into (identity without decimation)
  std::vector<int> mesh_vertex;       ///< #V_proxy: the mesh vertex at each proxy vertex's position
  LaplaceBasis basis;                 ///< basis of the proxy
  std::shared_ptr<const HeatMethodSolver> solver;  ///< heat-method geodesics on the proxy (for the landmark map)
  Eigen::MatrixXd mesh_basis;         ///< #V × basis_size: the basis at every mesh vertex
  bool decimated = false;             ///< whether the proxy is a decimated copy
};

/// \brief Check the options' ranges. \throw InvalidInputError naming the option.
void validate_options(const DenseShapeOptions& options);

/// \brief Proxy, basis and mesh-resolution basis of `mesh`.
/// \throw InvalidInputError for bad options or a mesh too small for the basis; SolverError when
///        the eigensolver fails.
DenseShape prepare_dense_shape(const TriangleMesh& mesh, const DenseShapeOptions& options = {});

}  // namespace symcorr
