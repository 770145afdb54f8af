#include "symcorr/skeleton/mcf_skeleton.h"

// Route CGAL's item allocations through the deterministic arena (see deterministic_arena.h).
#include "deterministic_arena.h"
#define CGAL_ALLOCATOR(T) ::symcorr::detail::ArenaAllocator<T>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/boost/graph/graph_traits_TriMesh_ArrayKernelT.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>

#include "openmesh_types.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/topology.h"

namespace symcorr {

RawSkeleton mean_curvature_skeleton(const TriangleMesh& mesh, const McfOptions& o,
                                    const std::function<void(double)>& progress) {
  using detail::OMesh;
  OMesh om;
  if (!detail::to_openmesh(mesh, om))
    throw TopologyError("skeletonization needs a manifold, consistently oriented mesh");
  for (auto heh : om.halfedges())
    if (om.is_boundary(heh)) throw TopologyError("skeletonization needs a closed mesh (found a border)");
  for (auto vh : om.vertices())
    if (om.is_isolated(vh)) throw TopologyError("skeletonization needs a mesh without isolated vertices");
  if (face_components(mesh).count != 1)
    throw TopologyError("skeletonization needs a single connected component");

  using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<OMesh>;
  RawSkeleton raw;
  std::exception_ptr callback_error;  // an exception of `progress` is not a CGAL failure: rethrown as is
  try {
    detail::ArenaScope arena;  // must outlive every CGAL object below
    Skeletonization mcs(om);
    mcs.set_max_triangle_angle(o.max_triangle_angle_deg * CGAL_PI / 180.0);
    mcs.set_min_edge_length(o.min_edge_length_ratio * bounding_box_diagonal(mesh));
    mcs.set_quality_speed_tradeoff(o.quality_speed_tradeoff);
    mcs.set_is_medially_centered(o.is_medially_centered);
    mcs.set_medially_centered_speed_tradeoff(o.medially_centered_speed_tradeoff);
    mcs.set_area_variation_factor(o.area_variation_factor);
    mcs.set_max_iterations(static_cast<std::size_t>(o.max_iterations));
    // Skeletonization::operator() is contract_until_convergence() + convert_to_skeleton().
    // The loop below is contract_until_convergence() step by step (same calls, same
    // area test, same iteration cap), so that progress can be reported per iteration.
    const typename Skeletonization::Traits traits;
    auto meso_area = [&]() {
      return CGAL::Polygon_mesh_processing::area(mcs.meso_skeleton(), CGAL::parameters::geom_traits(traits));
    };
    const double original_area = meso_area();
    double last_area = 0.0, shown = 0.0, first_ratio = 0.0;
    const std::size_t max_iterations = static_cast<std::size_t>(o.max_iterations);
    for (std::size_t iteration = 0;;) {
      mcs.contract_geometry();
      mcs.remesh();
      mcs.detect_degeneracies();
      const double area = meso_area();
      const double area_ratio = std::fabs(last_area - area) / original_area;
      if (area_ratio < o.area_variation_factor) break;
      last_area = area;
      ++iteration;
      if (iteration >= max_iterations) break;
      if (progress) {
        // Convergence is |area change| / input area < area_variation_factor; the change
        // shrinks roughly geometrically, so progress is measured on its logarithm from
        // the first iteration's change to that threshold.
        if (iteration == 1) first_ratio = area_ratio;
        double f = double(iteration) / double(max_iterations);
        if (first_ratio > o.area_variation_factor && area_ratio > 0)
          f = std::max(f, std::log(first_ratio / area_ratio) / std::log(first_ratio / o.area_variation_factor));
        f = std::min(f, 1.0);
        if (f > shown) {
          shown = f;
          try {
            progress(shown);
          } catch (...) {
            callback_error = std::current_exception();
            break;
          }
        }
      }
    }
    typename Skeletonization::Skeleton skel;
    if (!callback_error) mcs.convert_to_skeleton(skel);
    const auto n = boost::num_vertices(skel);
    raw.positions.resize(static_cast<Eigen::Index>(n), 3);
    raw.node_vertices.resize(n);
    for (auto v : CGAL::make_range(boost::vertices(skel))) {
      const auto& p = skel[v].point;
      raw.positions.row(static_cast<Eigen::Index>(v)) << p.x(), p.y(), p.z();
      for (auto iv : skel[v].vertices) raw.node_vertices[v].push_back(iv.idx());
    }
    for (auto e : CGAL::make_range(boost::edges(skel))) {
      const int a = static_cast<int>(boost::source(e, skel)), b = static_cast<int>(boost::target(e, skel));
      if (a != b) raw.edges.push_back({std::min(a, b), std::max(a, b)});
    }
  } catch (const std::exception& e) {
    throw SolverError(std::string("mean curvature skeletonization failed: ") + e.what());
  }
  if (callback_error) std::rethrow_exception(callback_error);
  if (raw.positions.rows() == 0 || !raw.positions.allFinite())
    throw SolverError("mean curvature skeletonization produced no usable nodes");
  return raw;
}

}  // namespace symcorr
