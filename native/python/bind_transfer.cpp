// Dense vertex maps from matched landmarks (attribute / skin-weight transfer).
#include "bindings.h"
#include "symcorr/transfer/landmark_map.h"

namespace symcorr::python {

void bind_transfer(py::module_& m) {
  m.def(
      "landmark_map",
      [](const py::object& VS, const py::object& FS, const py::object& VT, const py::object& FT,
         const std::vector<std::pair<int, int>>& pairs) {
        const TriangleMesh source = mesh_from_arrays(VS, FS);
        const TriangleMesh target = mesh_from_arrays(VT, FT);
        LandmarkMap map;
        {
          py::gil_scoped_release release;
          map = landmark_vertex_map(source, target, pairs);
        }
        return py::make_tuple(map.source_vertex, map.residual);
      },
      py::arg("source_vertices"), py::arg("source_faces"), py::arg("target_vertices"), py::arg("target_faces"),
      py::arg("pairs"),
      "Dense map: for every target vertex the source vertex with the nearest vector of geodesic distances to the "
      "landmark pairs (source vertex, target vertex). Returns (source_vertex #Vt int array, residual #Vt).");
  m.def(
      "landmark_maps",
      [](const py::object& VS, const py::object& FS, const py::object& VT, const py::object& FT,
         const std::vector<std::pair<int, int>>& pairs) {
        const TriangleMesh source = mesh_from_arrays(VS, FS);
        const TriangleMesh target = mesh_from_arrays(VT, FT);
        LandmarkMaps maps;
        {
          py::gil_scoped_release release;
          maps = landmark_vertex_maps(source, target, pairs);
        }
        return py::make_tuple(maps.to_source.source_vertex, maps.to_target.source_vertex);
      },
      py::arg("source_vertices"), py::arg("source_faces"), py::arg("target_vertices"), py::arg("target_faces"),
      py::arg("pairs"),
      "Both directions of landmark_map from one set of geodesic descriptors: returns "
      "(source vertex of each target vertex, target vertex of each source vertex).");
}

}  // namespace symcorr::python
