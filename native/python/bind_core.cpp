// Exceptions, mesh conversion and validation.
#include "bindings.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/validate_mesh.h"

namespace symcorr::python {

TriangleMesh mesh_from_arrays(const py::object& vertices, const py::object& faces) {
  auto V = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices);
  if (!V) throw InvalidInputError("vertices must be convertible to a float array");
  auto F = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(faces);
  if (!F) throw InvalidInputError("faces must be convertible to an integer array");
  if (V.ndim() != 2 || V.shape(1) != 3) throw InvalidInputError("vertices must have shape (n, 3)");
  if (F.ndim() != 2 || F.shape(1) < 3) throw InvalidInputError("faces must have shape (m, 3) (or (m, k>3) polygons)");
  TriangleMesh mesh;
  const auto nv = V.shape(0), nf = F.shape(0), k = F.shape(1);
  mesh.V.resize(nv, 3);
  auto v = V.unchecked<2>();
  for (py::ssize_t i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) mesh.V(i, c) = v(i, c);
  auto f = F.unchecked<2>();
  mesh.F.resize(nf * (k - 2), 3);
  Eigen::Index t = 0;
  for (py::ssize_t i = 0; i < nf; ++i)
    for (py::ssize_t j = 1; j + 1 < k; ++j) {
      long long ids[3] = {f(i, 0), f(i, j), f(i, j + 1)};
      for (int c = 0; c < 3; ++c)
        if (ids[c] < 0 || ids[c] >= nv)
          throw InvalidInputError("face " + std::to_string(i) + " refers to vertex " + std::to_string(ids[c]) +
                                  " but there are " + std::to_string(nv) + " vertices");
      mesh.F.row(t++) << int(ids[0]), int(ids[1]), int(ids[2]);
      mesh.face_polygon.push_back(static_cast<int>(i));
    }
  return mesh;
}

void bind_core(py::module_& m) {
  using namespace pybind11::literals;
  // Exception hierarchy: symcorr.Error(RuntimeError) and subclasses that are also
  // the matching builtin (ValueError / OSError) so generic handlers work.
  auto builtins = py::module_::import("builtins");
  py::object runtime_error = builtins.attr("RuntimeError");
  py::object type = builtins.attr("type");
  py::object base = type("Error", py::make_tuple(runtime_error), py::dict("__module__"_a = "symcorr"));
  auto make = [&](const char* name, py::object extra) {
    py::tuple bases = extra.is_none() ? py::make_tuple(base) : py::make_tuple(base, extra);
    return type(name, bases, py::dict("__module__"_a = "symcorr"));
  };
  py::object invalid = make("InvalidInputError", builtins.attr("ValueError"));
  py::object ioerr = make("IOError", builtins.attr("OSError"));
  py::object topo = make("TopologyError", py::none());
  py::object solver = make("SolverError", py::none());
  m.attr("Error") = base;
  m.attr("InvalidInputError") = invalid;
  m.attr("IOError") = ioerr;
  m.attr("TopologyError") = topo;
  m.attr("SolverError") = solver;
  // Keep the Python objects alive for the translator.
  static py::object s_base = base, s_invalid = invalid, s_io = ioerr, s_topo = topo, s_solver = solver;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInputError& e) {
      PyErr_SetString(s_invalid.ptr(), e.what());
    } catch (const IOError& e) {
      PyErr_SetString(s_io.ptr(), e.what());
    } catch (const TopologyError& e) {
      PyErr_SetString(s_topo.ptr(), e.what());
    } catch (const SolverError& e) {
      PyErr_SetString(s_solver.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(s_base.ptr(), e.what());
    }
  });

  m.def(
      "validate_mesh",
      [](const py::object& V, const py::object& F) {
        const TriangleMesh mesh = mesh_from_arrays(V, F);
        MeshReport r;
        {
          py::gil_scoped_release release;  // 0.3 s on 371k faces: other Python threads run meanwhile
          r = validate_mesh(mesh);
        }
        py::dict d;
        d["n_vertices"] = r.n_vertices;
        d["n_faces"] = r.n_faces;
        d["n_degenerate_faces"] = r.n_degenerate_faces;
        d["n_unreferenced_vertices"] = r.n_unreferenced_vertices;
        d["n_components"] = r.n_components;
        d["n_boundary_edges"] = r.n_boundary_edges;
        d["n_nonmanifold_edges"] = r.n_nonmanifold_edges;
        d["bbox_diagonal"] = r.bbox_diagonal;
        d["area"] = r.area;
        d["is_closed"] = r.is_closed();
        d["summary"] = r.summary();
        return d;
      },
      py::arg("vertices"), py::arg("faces"),
      "Validate a mesh; returns a dict of counts. Raises InvalidInputError on unusable input.");
}

}  // namespace symcorr::python
