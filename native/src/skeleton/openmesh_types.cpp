#include "openmesh_types.h"

#include <OpenMesh/Core/System/omstream.hh>

namespace symcorr::detail {

bool to_openmesh(const TriangleMesh& m, OMesh& out) {
  omerr().disable();  // failures are reported through the return value
  out.clear();
  out.reserve(m.n_vertices(), 3 * m.n_faces() / 2, m.n_faces());
  for (int i = 0; i < m.n_vertices(); ++i) out.add_vertex(OMesh::Point(m.V(i, 0), m.V(i, 1), m.V(i, 2)));
  for (int f = 0; f < m.n_faces(); ++f) {
    const OMesh::VertexHandle a(m.F(f, 0)), b(m.F(f, 1)), c(m.F(f, 2));
    if (a == b || b == c || a == c) return false;
    if (!out.add_face(a, b, c).is_valid()) return false;
  }
  return true;
}

TriangleMesh from_openmesh(const OMesh& om, std::vector<int>* vertex_index) {
  std::vector<int> idx(om.n_vertices(), -1);
  int nv = 0;
  for (auto vh : om.vertices())
    if (!om.status(vh).deleted()) idx[vh.idx()] = nv++;
  int nf = 0;
  for (auto fh : om.faces())
    if (!om.status(fh).deleted()) ++nf;
  TriangleMesh out;
  out.V.resize(nv, 3);
  for (auto vh : om.vertices())
    if (idx[vh.idx()] >= 0) {
      const auto& p = om.point(vh);
      out.V.row(idx[vh.idx()]) << p[0], p[1], p[2];
    }
  out.F.resize(nf, 3);
  out.face_polygon.resize(nf);
  int f = 0;
  for (auto fh : om.faces()) {
    if (om.status(fh).deleted()) continue;
    int k = 0;
    for (auto vh : om.fv_range(fh)) out.F(f, k++) = idx[vh.idx()];
    out.face_polygon[f] = f;
    ++f;
  }
  if (vertex_index) *vertex_index = std::move(idx);
  return out;
}

}  // namespace symcorr::detail
