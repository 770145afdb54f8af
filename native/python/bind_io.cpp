// Mesh and skeleton file I/O.
#include "bindings.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/io/skeleton_json.h"

namespace symcorr::python {

std::string path_from(const py::object& path, const char* argument) {
  const py::object fspath = py::module_::import("os").attr("fspath");
  py::object s;
  try {
    s = fspath(path);
  } catch (py::error_already_set&) {
    throw py::type_error(std::string(argument) + " must be a str or os.PathLike, not " +
                         py::str(path.get_type().attr("__name__")).cast<std::string>());
  }
  if (!py::isinstance<py::str>(s))
    throw py::type_error(std::string(argument) + " must be a text path (bytes paths are not supported)");
  return s.cast<std::string>();
}

ProgressCallback progress_from(const py::object& progress) {
  py::object cb = progress;
  return [cb](const std::string& stage, double fraction) {
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!cb.is_none()) cb(stage, fraction);
  };
}

void bind_io(py::module_& m) {
  m.def(
      "read_mesh",
      [](const py::object& p) {
        const std::string path = path_from(p);
        TriangleMesh mesh;
        {
          py::gil_scoped_release release;
          mesh = read_mesh(path);
        }
        return py::make_tuple(RowMatrixX3d(mesh.V), RowMatrixX3i(mesh.F));
      },
      py::arg("path"),
      "Read OBJ/OFF/PLY/STL (str or os.PathLike); returns (vertices #V×3 float64, faces #F×3 int32) in file "
      "vertex order. A truncated or malformed file raises ValueError naming the line or byte.");
  m.def(
      "write_mesh",
      [](const py::object& p, const py::object& V, const py::object& F) {
        const std::string path = path_from(p);
        const TriangleMesh mesh = mesh_from_arrays(V, F);
        py::gil_scoped_release release;
        write_mesh(path, mesh);
      },
      py::arg("path"), py::arg("vertices"), py::arg("faces"),
      "Write OBJ/OFF/PLY/STL (ASCII, 17 digits). The file appears whole or not at all: a failed write leaves an "
      "earlier file as it was.");
  m.def(
      "parse_mesh",
      [](const py::bytes& data, const std::string& format) {
        const std::string bytes = data;
        TriangleMesh mesh;
        {
          py::gil_scoped_release release;
          mesh = parse_mesh(bytes, format);
        }
        return py::make_tuple(RowMatrixX3d(mesh.V), RowMatrixX3i(mesh.F));
      },
      py::arg("data"), py::arg("format"),
      "Parse the bytes of an OBJ/OFF/PLY/STL file already in memory; format is 'obj', 'off', 'ply' or 'stl'.");
}

}  // namespace symcorr::python
