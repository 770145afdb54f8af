#include "symcorr/skeleton/decimate_tracked.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Utils/HeapT.hh>
#include <algorithm>
#include <cfloat>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numeric>

#include "openmesh_types.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/surface_frame.h"

namespace symcorr {
namespace {

using detail::OMesh;
using CollapseInfo = OpenMesh::Decimater::CollapseInfoT<OMesh>;

constexpr double kMaxNormalDeviationDeg = 60.0;

// Binary decimater module that accepts every collapse and records v0 -> v1
// (used by the reference implementation).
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

DecimatedMesh identity_result(const TriangleMesh& mesh) {
  DecimatedMesh out;
  out.mesh = mesh;
  out.vertex_map.resize(mesh.n_vertices());
  std::iota(out.vertex_map.begin(), out.vertex_map.end(), 0);
  return out;
}

// Compacted output; each input vertex follows its collapse chain to a surviving vertex.
DecimatedMesh tracked_result(const OMesh& om, const std::vector<int>& parent, int n_input) {
  DecimatedMesh out;
  std::vector<int> idx;
  out.mesh = detail::from_openmesh(om, &idx);
  out.vertex_map.resize(n_input);
  for (int v = 0; v < n_input; ++v) {
    int r = v;
    for (int guard = 0; idx[r] < 0 && guard < n_input; ++guard) r = parent[r];
    out.vertex_map[v] = idx[r];
  }
  return out;
}

// Quadric decimation with the decisions of OpenMesh's DecimaterT (modules
// Quadric + AspectRatio + NormalFlipping, vertex-based heap), evaluated lazily.
//
// DecimaterT::heap_vertex evaluates, for every outgoing half-edge of a vertex,
// the topological test, the aspect-ratio test and the normal-flip test (each
// walks the one-ring and recomputes triangle shapes), and only then the quadric
// error, to keep the legal half-edge of smallest error (the first one on ties).
// The quadric error is a few multiply-adds, so here it is computed first for
// every half-edge, the candidates are sorted by (error, position in the
// circulation), and the expensive tests run in that order until one passes.
// That picks exactly the half-edge DecimaterT picks. The heap (OpenMesh's
// HeapT with DecimaterT's interface), the collapse loop, the face-normal
// updates and the module pre-processing are the same as DecimaterT's, so the
// output is identical, collapse for collapse (checked by
// `DecimateTrackedTest.matches_the_openmesh_decimater`).
class LazyQuadricDecimater {
 public:
  using VertexHandle = OMesh::VertexHandle;
  using HalfedgeHandle = OMesh::HalfedgeHandle;
  using HeapInterface = OpenMesh::Decimater::DecimaterT<OMesh>::HeapInterface;
  using Heap = OpenMesh::Utils::HeapT<VertexHandle, HeapInterface>;

  LazyQuadricDecimater(OMesh& mesh, double max_aspect_ratio)
      : mesh_(mesh), parent_(mesh.n_vertices()) {
    std::iota(parent_.begin(), parent_.end(), 0);
    mesh_.request_vertex_status();
    mesh_.request_edge_status();
    mesh_.request_face_status();
    quadric_ = std::make_unique<OpenMesh::Decimater::ModQuadricT<OMesh>>(mesh_);
    if (max_aspect_ratio > 0) aspect_ = std::make_unique<OpenMesh::Decimater::ModAspectRatioT<OMesh>>(mesh_);
    normal_flip_ = std::make_unique<OpenMesh::Decimater::ModNormalFlippingT<OMesh>>(mesh_);
    quadric_->unset_max_err();
    normal_flip_->set_max_normal_deviation(kMaxNormalDeviationDeg);
    if (aspect_) aspect_->set_aspect_ratio(static_cast<float>(max_aspect_ratio));
    quadric_->initialize();
    if (aspect_) aspect_->initialize();
    normal_flip_->initialize();
    mesh_.add_property(collapse_target_);
    mesh_.add_property(priority_);
    mesh_.add_property(heap_position_);
  }
  ~LazyQuadricDecimater() {
    mesh_.remove_property(collapse_target_);
    mesh_.remove_property(priority_);
    mesh_.remove_property(heap_position_);
    normal_flip_.reset();
    aspect_.reset();
    quadric_.reset();
    mesh_.release_vertex_status();
    mesh_.release_edge_status();
    mesh_.release_face_status();
  }

  const std::vector<int>& parent() const { return parent_; }

  // DecimaterT::decimate(n_collapses); `progress` gets the fraction of collapses done.
  size_t decimate(size_t n_collapses, const std::function<void(double)>& progress) {
    HeapInterface hi(mesh_, priority_, heap_position_);
    heap_ = std::make_unique<Heap>(hi);
    heap_->reserve(mesh_.n_vertices());
    for (auto vh : mesh_.vertices()) {
      heap_->reset_heap_position(vh);
      if (!mesh_.status(vh).deleted()) heap_vertex(vh);
    }
    std::vector<VertexHandle> support;
    support.reserve(15);
    size_t done = 0;
    const size_t report_every = std::max<size_t>(1, n_collapses / 20);
    while (!heap_->empty() && done < n_collapses) {
      const VertexHandle vp = heap_->front();
      const HalfedgeHandle v0v1 = mesh_.property(collapse_target_, vp);
      heap_->pop_front();
      CollapseInfo ci(mesh_, v0v1);
      if (!is_collapse_legal(ci)) continue;
      support.clear();
      for (auto vv = mesh_.vv_iter(ci.v0); vv.is_valid(); ++vv) support.push_back(*vv);
      // Pre-processing in DecimaterT's module order: aspect ratio, normal flipping, tracking, quadric.
      if (aspect_) aspect_->preprocess_collapse(ci);
      normal_flip_->preprocess_collapse(ci);
      parent_[ci.v0.idx()] = ci.v1.idx();
      quadric_->preprocess_collapse(ci);
      mesh_.collapse(v0v1);
      ++done;
      for (auto vf = mesh_.vf_iter(ci.v1); vf.is_valid(); ++vf)
        if (!mesh_.status(*vf).deleted()) mesh_.set_normal(*vf, mesh_.calc_face_normal(*vf));
      if (aspect_) aspect_->postprocess_collapse(ci);
      normal_flip_->postprocess_collapse(ci);
      quadric_->postprocess_collapse(ci);
      for (VertexHandle s : support) heap_vertex(s);
      if (progress && done % report_every == 0) progress(double(done) / double(n_collapses));
    }
    heap_.reset();
    return done;
  }

 private:
  struct Candidate {
    float priority;
    int order;
    HalfedgeHandle heh;
  };

  // The mesh queries below are OpenMesh's TriConnectivity::is_collapse_ok,
  // PolyConnectivity::find_halfedge and ::valence, written with the inline
  // accessors: the packaged libOpenMeshCore is built with assertions, and its
  // property accesses then compare type-name strings, which made these three
  // calls about a third of the decimation time. They return the same values.

  // Outgoing half-edge _from -> _to exists.
  bool has_halfedge(VertexHandle from, VertexHandle to) const {
    for (OMesh::ConstVertexOHalfedgeIter voh(mesh_, from); voh.is_valid(); ++voh)
      if (mesh_.to_vertex_handle(*voh) == to) return true;
    return false;
  }
  unsigned valence(VertexHandle vh) const {
    unsigned n = 0;
    for (OMesh::ConstVertexOHalfedgeIter voh(mesh_, vh); voh.is_valid(); ++voh) ++n;
    return n;
  }
  // TriConnectivity::is_collapse_ok: the link condition and the boundary rules.
  bool is_collapse_ok(HalfedgeHandle v0v1) {
    if (mesh_.status(mesh_.edge_handle(v0v1)).deleted()) return false;
    const HalfedgeHandle v1v0 = mesh_.opposite_halfedge_handle(v0v1);
    const VertexHandle v0 = mesh_.to_vertex_handle(v1v0), v1 = mesh_.to_vertex_handle(v0v1);
    if (mesh_.status(v0).deleted() || mesh_.status(v1).deleted()) return false;
    VertexHandle vl, vr;
    if (!mesh_.is_boundary(v0v1)) {
      const HalfedgeHandle h1 = mesh_.next_halfedge_handle(v0v1), h2 = mesh_.next_halfedge_handle(h1);
      vl = mesh_.to_vertex_handle(h1);
      if (mesh_.is_boundary(mesh_.opposite_halfedge_handle(h1)) && mesh_.is_boundary(mesh_.opposite_halfedge_handle(h2)))
        return false;
    }
    if (!mesh_.is_boundary(v1v0)) {
      const HalfedgeHandle h1 = mesh_.next_halfedge_handle(v1v0), h2 = mesh_.next_halfedge_handle(h1);
      vr = mesh_.to_vertex_handle(h1);
      if (mesh_.is_boundary(mesh_.opposite_halfedge_handle(h1)) && mesh_.is_boundary(mesh_.opposite_halfedge_handle(h2)))
        return false;
    }
    if (vl == vr) return false;
    // The one-rings of v0 and v1 may share vl and vr only.
    ring_.clear();
    for (OMesh::ConstVertexVertexIter vv(mesh_, v1); vv.is_valid(); ++vv) ring_.push_back(*vv);
    for (OMesh::ConstVertexVertexIter vv(mesh_, v0); vv.is_valid(); ++vv)
      if (*vv != vl && *vv != vr && std::find(ring_.begin(), ring_.end(), *vv) != ring_.end()) return false;
    if (mesh_.is_boundary(v0) && mesh_.is_boundary(v1) && !mesh_.is_boundary(v0v1) && !mesh_.is_boundary(v1v0))
      return false;
    return true;
  }

  // BaseDecimaterT::is_collapse_legal (topology, locked / feature / boundary rules).
  bool is_collapse_legal(const CollapseInfo& ci) {
    if (mesh_.status(ci.v0).locked()) return false;
    if (!is_collapse_ok(ci.v0v1)) return false;
    if (ci.vl.is_valid() && ci.vr.is_valid() && has_halfedge(ci.vl, ci.vr) && valence(ci.vl) == 3 &&
        valence(ci.vr) == 3)
      return false;
    if (mesh_.status(ci.v0).feature() && !mesh_.status(mesh_.edge_handle(ci.v0v1)).feature()) return false;
    if (mesh_.is_boundary(ci.v0)) {
      if (!mesh_.is_boundary(ci.v1)) return false;
      if (ci.vl.is_valid() && ci.vr.is_valid()) return false;
    }
    if (mesh_.cw_rotated_halfedge_handle(mesh_.cw_rotated_halfedge_handle(ci.v0v1)) == ci.v0v1) return false;
    return true;
  }

  // The binary modules of BaseDecimaterT::collapse_priority, in their order.
  bool binary_modules_accept(const CollapseInfo& ci) {
    if (aspect_ && aspect_->collapse_priority(ci) < 0.0f) return false;
    if (normal_flip_->collapse_priority(ci) < 0.0f) return false;
    return true;
  }

  // DecimaterT::heap_vertex with the quadric error evaluated first (see the class comment).
  void heap_vertex(VertexHandle vh) {
    candidates_.clear();
    int order = 0;
    for (OMesh::VertexOHalfedgeIter voh(mesh_, vh); voh.is_valid(); ++voh, ++order) {
      const CollapseInfo ci(mesh_, *voh);
      const float prio = quadric_->collapse_priority(ci);
      if (prio >= 0.0f && prio < FLT_MAX) candidates_.push_back({prio, order, *voh});
    }
    std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
      return a.priority < b.priority || (a.priority == b.priority && a.order < b.order);
    });
    HalfedgeHandle target;
    float best = -1.0f;
    for (const Candidate& c : candidates_) {
      const CollapseInfo ci(mesh_, c.heh);
      if (is_collapse_legal(ci) && binary_modules_accept(ci)) {
        target = c.heh;
        best = c.priority;
        break;
      }
    }
    mesh_.property(collapse_target_, vh) = target;
    if (target.is_valid()) {
      mesh_.property(priority_, vh) = best;
      if (heap_->is_stored(vh))
        heap_->update(vh);
      else
        heap_->insert(vh);
    } else {
      if (heap_->is_stored(vh)) heap_->remove(vh);
      mesh_.property(priority_, vh) = -1;
    }
  }

  OMesh& mesh_;
  std::vector<int> parent_;
  std::unique_ptr<OpenMesh::Decimater::ModQuadricT<OMesh>> quadric_;
  std::unique_ptr<OpenMesh::Decimater::ModAspectRatioT<OMesh>> aspect_;
  std::unique_ptr<OpenMesh::Decimater::ModNormalFlippingT<OMesh>> normal_flip_;
  std::unique_ptr<Heap> heap_;
  std::vector<Candidate> candidates_;
  std::vector<VertexHandle> ring_;
  OpenMesh::VPropHandleT<HalfedgeHandle> collapse_target_;
  OpenMesh::VPropHandleT<float> priority_;
  OpenMesh::VPropHandleT<int> heap_position_;
};

void build_openmesh(const TriangleMesh& mesh, OMesh& om) {
  if (!detail::to_openmesh(mesh, om))
    throw TopologyError("decimation needs a manifold, consistently oriented mesh");
  om.request_face_normals();
  om.update_face_normals();
}

}  // namespace

DecimatedMesh decimate_tracked(const TriangleMesh& mesh, int target_vertices, double max_aspect_ratio,
                               const std::function<void(double)>& progress) {
  if (target_vertices <= 0 || mesh.n_vertices() <= target_vertices) return identity_result(mesh);
  OMesh om;
  build_openmesh(mesh, om);
  std::vector<int> parent;
  {
    LazyQuadricDecimater dec(om, max_aspect_ratio);
    dec.decimate(om.n_vertices() - static_cast<size_t>(target_vertices), progress);
    parent = dec.parent();
  }
  return tracked_result(om, parent, mesh.n_vertices());
}

DecimatedMesh decimate_tracked_frame_free(const TriangleMesh& mesh, int target_vertices, double max_aspect_ratio,
                                          const std::function<void(double)>& progress) {
  if (target_vertices <= 0 || mesh.n_vertices() <= target_vertices) return identity_result(mesh);
  const UnitFrameCopy unit = unit_frame_copy(mesh);
  if (!unit.ok) return decimate_tracked(mesh, target_vertices, max_aspect_ratio, progress);
  DecimatedMesh d = decimate_tracked(unit.mesh, target_vertices, max_aspect_ratio, progress);
  // Back to the input's coordinates: each output vertex is the input vertex at its position.
  std::vector<int> origin(d.mesh.n_vertices(), -1);
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const int o = d.vertex_map[v];
    if (o >= 0 && origin[o] < 0 && unit.mesh.V.row(v) == d.mesh.V.row(o)) origin[o] = v;
  }
  const Eigen::MatrixXd world = unit.to_world(d.mesh.V);
  for (int o = 0; o < d.mesh.n_vertices(); ++o)
    if (origin[o] >= 0) d.mesh.V.row(o) = mesh.V.row(origin[o]);
    else d.mesh.V.row(o) = world.row(o);
  return d;
}

DecimatedMesh decimate_tracked_reference(const TriangleMesh& mesh, int target_vertices, double max_aspect_ratio) {
  if (target_vertices <= 0 || mesh.n_vertices() <= target_vertices) return identity_result(mesh);
  OMesh om;
  build_openmesh(mesh, om);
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
  dec.module(normal_flip).set_max_normal_deviation(kMaxNormalDeviationDeg);
  if (max_aspect_ratio > 0) dec.module(aspect).set_aspect_ratio(static_cast<float>(max_aspect_ratio));
  if (!dec.initialize()) throw TopologyError("cannot initialize the decimater");
  dec.decimate_to(static_cast<size_t>(target_vertices));
  return tracked_result(om, dec.module(track).parent(), mesh.n_vertices());
}

}  // namespace symcorr
