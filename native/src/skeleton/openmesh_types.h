#pragma once
// Private: the OpenMesh mesh type used inside the skeleton stage (double precision points).
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "symcorr/core/mesh.h"

namespace symcorr::detail {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge | OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

/// Builds an OpenMesh mesh from vertex/face arrays. Returns false when a face
/// cannot be added (non-manifold or inconsistently oriented configuration).
bool to_openmesh(const TriangleMesh& m, OMesh& out);

/// Compacted copy of the non-deleted part of `om` as arrays; `vertex_index`
/// receives, for each OpenMesh vertex index, its row in the result (-1 if deleted).
TriangleMesh from_openmesh(const OMesh& om, std::vector<int>* vertex_index = nullptr);

}  // namespace symcorr::detail
