#include "symcorr/core/validate_mesh.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/topology.h"

namespace symcorr {

bool is_degenerate_face(const TriangleMesh& mesh, int f, double eps_area) {
  const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
  if (a == b || b == c || a == c) return true;
  const Eigen::Vector3d p0 = mesh.V.row(a).transpose(), p1 = mesh.V.row(b).transpose(),
                        p2 = mesh.V.row(c).transpose();
  return 0.5 * (p1 - p0).cross(p2 - p0).norm() <= eps_area;
}

std::string MeshReport::summary() const {
  std::ostringstream os;
  os << n_vertices << " vertices, " << n_faces << " faces, " << n_components << " component(s), "
     << n_boundary_edges << " boundary edges, " << n_nonmanifold_edges << " non-manifold edges, "
     << n_degenerate_faces << " degenerate faces";
  return os.str();
}

MeshReport validate_mesh(const TriangleMesh& mesh) {
  MeshReport r;
  r.n_vertices = mesh.n_vertices();
  r.n_faces = mesh.n_faces();
  if (r.n_vertices == 0) throw InvalidInputError("mesh has no vertices");
  if (r.n_faces == 0) throw InvalidInputError("mesh has no faces (a point cloud cannot be processed)");
  for (int i = 0; i < r.n_vertices; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.V(i, k))) {
        std::ostringstream os;
        os << "vertex " << i << " has a non-finite coordinate (" << mesh.V(i, 0) << ", " << mesh.V(i, 1)
           << ", " << mesh.V(i, 2) << ")";
        throw InvalidInputError(os.str());
      }
  for (int f = 0; f < r.n_faces; ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= r.n_vertices) {
        std::ostringstream os;
        os << "face " << f << " refers to vertex " << mesh.F(f, k) << " but the mesh has "
           << r.n_vertices << " vertices";
        throw InvalidInputError(os.str());
      }
  r.bbox_diagonal = bounding_box_diagonal(mesh);
  if (!(r.bbox_diagonal > 0.0)) throw InvalidInputError("all vertices coincide (zero-size bounding box)");
  const double eps = kDegenerateAreaTolerance * r.bbox_diagonal * r.bbox_diagonal;
  std::vector<bool> keep(r.n_faces);
  for (int f = 0; f < r.n_faces; ++f) {
    keep[f] = !is_degenerate_face(mesh, f, eps);
    if (!keep[f]) ++r.n_degenerate_faces;
  }
  if (r.n_degenerate_faces == r.n_faces)
    throw InvalidInputError("all " + std::to_string(r.n_faces) + " faces are degenerate (zero area)");
  const FaceComponents comps = face_components(mesh, keep);
  r.n_components = comps.count;
  for (int v : comps.vertex_component)
    if (v < 0) ++r.n_unreferenced_vertices;
  for (const EdgeUse& e : edge_uses(mesh, keep)) {
    if (e.faces == 1) ++r.n_boundary_edges;
    if (e.faces >= 3) ++r.n_nonmanifold_edges;
  }
  Eigen::VectorXd areas = face_areas(mesh);
  r.area = areas.sum();
  return r;
}

}  // namespace symcorr
