#pragma once
// Test helper: topology summary of a triangle mesh.
#include "symcorr/core/mesh.h"
#include "symcorr/core/topology.h"

namespace symcorr::test {

struct Topo {
  int n_boundary = 0;     // edges used by one face
  int n_nonmanifold = 0;  // edges used by >= 3 faces
  int n_components = 0;
  int euler = 0;          // V(referenced) - E + F
};

inline Topo topo(const TriangleMesh& m) {
  Topo t;
  const auto eu = edge_uses(m);
  for (const auto& e : eu) {
    if (e.faces == 1) ++t.n_boundary;
    if (e.faces >= 3) ++t.n_nonmanifold;
  }
  const FaceComponents c = face_components(m);
  t.n_components = c.count;
  int nv = 0;
  for (int v : c.vertex_component) nv += v >= 0 ? 1 : 0;
  t.euler = nv - static_cast<int>(eu.size()) + m.n_faces();
  return t;
}

}  // namespace symcorr::test
