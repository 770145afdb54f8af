// Dense surface maps: Laplace–Beltrami bases and the ZoomOut-refined map of a correspondence.
#include "bindings.h"
#include "symcorr/core/timer.h"
#include "symcorr/dense/dense_map.h"
#include "symcorr/dense/laplace_basis.h"
#include "symcorr/pipeline/dense_result.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <string>

namespace symcorr::python {

namespace {

/// A mesh with its prepared dense-map data (proxy, bases), reusable across pairs.
struct DenseSurface {
  TriangleMesh mesh;
  DenseShape shape;
  double prepare_ms = 0.0;
};

py::dict surface_map_dict(const SurfaceMap& m) {
  py::dict d;
  d["vertex"] = py::array_t<int>(static_cast<py::ssize_t>(m.vertex.size()), m.vertex.data());
  d["face"] = py::array_t<int>(static_cast<py::ssize_t>(m.face.size()), m.face.data());
  d["barycentric"] = m.barycentric;
  return d;
}

py::dict dense_map_dict(const DenseMap& map) {
  py::dict d;
  d["to_target"] = surface_map_dict(map.to_target);
  d["to_source"] = surface_map_dict(map.to_source);
  d["functional_map"] = map.functional_map;
  py::dict t;
  for (const auto& [name, ms] : map.timings.entries) t[py::str(name)] = ms;
  d["timings_ms"] = t;
  return d;
}

}  // namespace

void bind_dense(py::module_& m) {
  py::class_<DenseSurface, std::shared_ptr<DenseSurface>>(
      m, "DenseShape", "A mesh prepared for dense maps (proxy and Laplace-Beltrami basis): make it once with "
                       "symcorr.dense_shape and pass it to dense_map_prepared for every pair it takes part in.")
      .def_property_readonly("n_vertices", [](const DenseSurface& d) { return d.mesh.n_vertices(); })
      .def_property_readonly("basis_size", [](const DenseSurface& d) { return d.shape.basis.count(); })
      .def_property_readonly("proxy_vertices", [](const DenseSurface& d) { return d.shape.proxy.n_vertices(); })
      .def_property_readonly("decimated", [](const DenseSurface& d) { return d.shape.decimated; })
      .def_property_readonly("prepare_ms", [](const DenseSurface& d) { return d.prepare_ms; });
  m.def(
      "dense_shape",
      [](const py::object& V, const py::object& F, int basis_size, int proxy_vertices) {
        auto out = std::make_shared<DenseSurface>();
        out->mesh = mesh_from_arrays(V, F);
        DenseShapeOptions o;
        o.basis_size = basis_size;
        o.proxy_vertices = proxy_vertices;
        {
          py::gil_scoped_release release;
          StageTimings t;
          ScopedStageTimer timer(t, "prepare");
          out->shape = prepare_dense_shape(out->mesh, o);
          timer.stop();
          out->prepare_ms = t.get("prepare");
        }
        return out;
      },
      py::arg("vertices"), py::arg("faces"), py::arg("basis_size") = 100, py::arg("proxy_vertices") = 10000,
      "Prepare a mesh for dense maps (its proxy above proxy_vertices vertices, and basis_size eigenfunctions).");
  m.def(
      "dense_map_prepared",
      [](const DenseSurface& S, const DenseSurface& T, const std::vector<std::pair<int, int>>& pairs, int start_size,
         int step, int samples, double anchor_share, const std::optional<std::vector<bool>>& source_region,
         const std::optional<std::vector<bool>>& target_region) {
        DenseMapOptions o;
        o.basis_size = std::min(S.shape.basis.count(), T.shape.basis.count());
        o.start_size = std::min(start_size, o.basis_size);
        o.step = step;
        o.samples = samples;
        o.anchor_share = anchor_share;
        DenseMap map;
        {
          py::gil_scoped_release release;
          map = dense_map(S.mesh, S.shape, T.mesh, T.shape, pairs, o, source_region.value_or(std::vector<bool>{}),
                          target_region.value_or(std::vector<bool>{}));
        }
        return dense_map_dict(map);
      },
      py::arg("source"), py::arg("target"), py::arg("pairs"), py::arg("start_size") = 20, py::arg("step") = 5,
      py::arg("samples") = 1500, py::arg("anchor_share") = 0.25, py::arg("source_region") = py::none(),
      py::arg("target_region") = py::none(),
      "dense_map from two DenseShape objects (symcorr.dense_shape): the per-shape work done once; the basis size "
      "is the smaller of the two. Returns the same dict as dense_map.");
  m.def(
      "laplace_basis",
      [](const py::object& V, const py::object& F, int count) {
        const TriangleMesh mesh = mesh_from_arrays(V, F);
        LaplaceBasisOptions o;
        o.count = count;
        LaplaceBasis b;
        {
          py::gil_scoped_release release;
          b = laplace_basis(mesh, o);
        }
        return py::make_tuple(b.eigenvalues, b.eigenvectors, b.mass);
      },
      py::arg("vertices"), py::arg("faces"), py::arg("count") = 100,
      "The `count` lowest eigenpairs of the cotangent Laplace-Beltrami operator on the unit-area copy of the "
      "mesh: returns (eigenvalues ascending, #V x count M-orthonormal eigenvectors, #V lumped vertex areas).");
  m.def(
      "dense_map",
      [](const py::object& VS, const py::object& FS, const py::object& VT, const py::object& FT,
         const std::vector<std::pair<int, int>>& pairs, int basis_size, int start_size, int step, int samples,
         int proxy_vertices, double anchor_share, const std::optional<std::vector<bool>>& source_region,
         const std::optional<std::vector<bool>>& target_region) {
        const TriangleMesh source = mesh_from_arrays(VS, FS);
        const TriangleMesh target = mesh_from_arrays(VT, FT);
        DenseMapOptions o;
        o.basis_size = basis_size;
        o.start_size = start_size;
        o.step = step;
        o.samples = samples;
        o.proxy_vertices = proxy_vertices;
        o.anchor_share = anchor_share;
        DenseMap map;
        {
          py::gil_scoped_release release;
          map = dense_map(source, target, pairs, o, source_region.value_or(std::vector<bool>{}),
                          target_region.value_or(std::vector<bool>{}));
        }
        return dense_map_dict(map);
      },
      py::arg("source_vertices"), py::arg("source_faces"), py::arg("target_vertices"), py::arg("target_faces"),
      py::arg("pairs"), py::arg("basis_size") = 100, py::arg("start_size") = 20, py::arg("step") = 5,
      py::arg("samples") = 1500, py::arg("proxy_vertices") = 10000, py::arg("anchor_share") = 0.25,
      py::arg("source_region") = py::none(), py::arg("target_region") = py::none(),
      "Dense surface map of a correspondence given as landmark pairs (source vertex, target vertex): the landmark "
      "map refined by ZoomOut on proxies of at most about proxy_vertices vertices. Returns a dict: to_target / to_source (each: vertex, face, barycentric arrays, one "
      "row per vertex of the mapped shape; -1 = no image), functional_map, timings_ms. source_region / "
      "target_region (bool per vertex, e.g. from matched_regions) restrict the map to the parts with a counterpart.");
  m.def(
      "matched_regions",
      [](const PreparedShape& P, const PreparedShape& Q, const std::vector<std::pair<int, int>>& pairs) {
        MatchResult r;
        for (const auto& [a, b] : pairs) {
          if (a < 0 || a >= P.n_features() || b < 0 || b >= Q.n_features())
            throw InvalidInputError("matched_regions: feature pair (" + std::to_string(a) + ", " + std::to_string(b) +
                                    ") is out of range");
          r.matches.push_back({a, b, 1.0});
        }
        return py::make_tuple(matched_region(P, r, true), matched_region(Q, r, false));
      },
      py::arg("source"), py::arg("target"), py::arg("pairs"),
      "Vertices with a counterpart in a partial match given as feature-id pairs: those whose skeleton node lies "
      "in a sub-skeleton holding a matched feature. Returns (source flags, target flags) as lists of bool.");
}

}  // namespace symcorr::python
