// Mesh and skeleton file I/O.
#include "bindings.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/io/skeleton_json.h"

namespace symcorr::python {

void bind_io(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::string& path) {
        TriangleMesh mesh;
        {
          py::gil_scoped_release release;
          mesh = read_mesh(path);
        }
        return py::make_tuple(RowMatrixX3d(mesh.V), RowMatrixX3i(mesh.F));
      },
      py::arg("path"),
      "Read OBJ/OFF/PLY/STL; returns (vertices #V×3 float64, faces #F×3 int32) in file vertex order.");
  m.def(
      "write_mesh",
      [](const std::string& path, const py::object& V, const py::object& F) {
        write_mesh(path, mesh_from_arrays(V, F));
      },
      py::arg("path"), py::arg("vertices"), py::arg("faces"), "Write OBJ/OFF/PLY/STL (ASCII).");
}

}  // namespace symcorr::python
