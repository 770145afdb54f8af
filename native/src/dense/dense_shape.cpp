#include "symcorr/dense/dense_shape.h"

#include <numeric>
#include <string>

#include "symcorr/core/exceptions.h"
#include "symcorr/skeleton/decimate_tracked.h"

namespace symcorr {

void validate_options(const DenseShapeOptions& o) {
  if (o.basis_size < 2) throw InvalidInputError("dense shape: basis_size must be at least 2, got " + std::to_string(o.basis_size));
  if (o.proxy_vertices < 500)
    throw InvalidInputError("dense shape: proxy_vertices must be at least 500, got " + std::to_string(o.proxy_vertices));
}

DenseShape prepare_dense_shape(const TriangleMesh& mesh, const DenseShapeOptions& options) {
  validate_options(options);
  const int nv = mesh.n_vertices();
  DenseShape out;
  if (nv > options.proxy_vertices) {
    try {
      DecimatedMesh d = decimate_tracked_frame_free(mesh, options.proxy_vertices);
      out.proxy = std::move(d.mesh);
      out.proxy_vertex = std::move(d.vertex_map);
      out.decimated = true;
    } catch (const TopologyError&) {
      out.decimated = false;  // non-manifold: the mesh is its own proxy
    }
  }
  if (!out.decimated) {
    out.proxy = mesh;
    out.proxy_vertex.resize(static_cast<size_t>(nv));
    std::iota(out.proxy_vertex.begin(), out.proxy_vertex.end(), 0);
  }
  const int np = out.proxy.n_vertices();
  if (np <= options.basis_size)
    throw InvalidInputError("dense shape: the mesh has " + std::to_string(np) + " vertices, fewer than basis_size + 1 = " +
                            std::to_string(options.basis_size + 1));
  // Proxy vertices are mesh vertices left where they were: find each one's mesh vertex.
  out.mesh_vertex.assign(static_cast<size_t>(np), -1);
  for (int v = 0; v < nv; ++v) {
    const int p = out.proxy_vertex[v];
    if (p >= 0 && out.mesh_vertex[p] < 0 && mesh.V.row(v) == out.proxy.V.row(p)) out.mesh_vertex[p] = v;
  }
  for (int v = 0; v < nv; ++v) {  // a proxy vertex that moved (not expected): its first collapsed vertex
    const int p = out.proxy_vertex[v];
    if (p >= 0 && out.mesh_vertex[p] < 0) out.mesh_vertex[p] = v;
  }
  LaplaceBasisOptions bo;
  bo.count = options.basis_size;
  out.basis = laplace_basis(out.proxy, bo);
  out.solver = std::make_shared<const HeatMethodSolver>(out.proxy);
  if (!out.decimated) {
    out.mesh_basis = out.basis.eigenvectors;
    return out;
  }
  // Each mesh vertex: closest point of the proxy, searched from the vertex it was collapsed into.
  const Eigen::MatrixXd proxy_positions = out.proxy.V;
  const Eigen::MatrixXd mesh_positions = mesh.V;
  const SurfaceMap lift = project_to_surface(out.proxy, proxy_positions, mesh_positions, out.proxy_vertex);
  out.mesh_basis.resize(nv, options.basis_size);
  for (int v = 0; v < nv; ++v) {
    const int f = lift.face[v];
    if (f < 0) {
      out.mesh_basis.row(v) = out.proxy_vertex[v] >= 0 ? out.basis.eigenvectors.row(out.proxy_vertex[v]).eval()
                                                       : Eigen::RowVectorXd::Zero(options.basis_size).eval();
      continue;
    }
    out.mesh_basis.row(v) = lift.barycentric(v, 0) * out.basis.eigenvectors.row(out.proxy.F(f, 0)) +
                            lift.barycentric(v, 1) * out.basis.eigenvectors.row(out.proxy.F(f, 1)) +
                            lift.barycentric(v, 2) * out.basis.eigenvectors.row(out.proxy.F(f, 2));
  }
  return out;
}

}  // namespace symcorr
