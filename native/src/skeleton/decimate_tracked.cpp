#include "symcorr/skeleton/decimate_tracked.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <cstdlib>
#include <numeric>

#include "openmesh_types.h"
#include "symcorr/core/exceptions.h"

namespace symcorr {
namespace {

using detail::OMesh;

// Binary decimater module that accepts every collapse and records v0 -> v1.
template <class MeshT>
class ModTrackT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModTrackT, MeshT, Track);
  explicit ModTrackT(MeshT& mesh) : Base(mesh, true), parent_(mesh.n_vertices()) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  float collapse_priority(const CollapseInfo&) override { return Base::LEGAL_COLLAPSE; }
  void preprocess_collapse(const CollapseInfo& ci) override { parent_[ci.v0.idx()] = ci.v1.idx(); }
  const std::vector<int>& parent() const { return parent_; }

 private:
  std::vector<int> parent_;
};

}  // namespace

DecimatedMesh decimate_tracked(const TriangleMesh& mesh, int target_vertices, double max_aspect_ratio) {
  DecimatedMesh out;
  if (target_vertices <= 0 || mesh.n_vertices() <= target_vertices) {
    out.mesh = mesh;
    out.vertex_map.resize(mesh.n_vertices());
    std::iota(out.vertex_map.begin(), out.vertex_map.end(), 0);
    return out;
  }
  OMesh om;
  if (!detail::to_openmesh(mesh, om))
    throw TopologyError("decimation needs a manifold, consistently oriented mesh");
  om.request_face_normals();
  om.update_face_normals();
  using Decimater = OpenMesh::Decimater::DecimaterT<OMesh>;
  Decimater dec(om);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle normal_flip;
  typename ModTrackT<OMesh>::Handle track;
  OpenMesh::Decimater::ModAspectRatioT<OMesh>::Handle aspect;
  dec.add(quadric);
  if (max_aspect_ratio > 0) dec.add(aspect);
  dec.add(normal_flip);
  dec.add(track);
  dec.module(quadric).unset_max_err();
  dec.module(normal_flip).set_max_normal_deviation(60.0);
  if (max_aspect_ratio > 0) dec.module(aspect).set_aspect_ratio(static_cast<float>(max_aspect_ratio));
  if (!dec.initialize()) throw TopologyError("cannot initialize the decimater");
  dec.decimate_to(static_cast<size_t>(target_vertices));
  std::vector<int> idx;
  out.mesh = detail::from_openmesh(om, &idx);
  const std::vector<int>& parent = dec.module(track).parent();
  out.vertex_map.resize(mesh.n_vertices());
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    int r = v;
    for (int guard = 0; idx[r] < 0 && guard < mesh.n_vertices(); ++guard) r = parent[r];
    out.vertex_map[v] = idx[r];
  }
  return out;
}

}  // namespace symcorr
