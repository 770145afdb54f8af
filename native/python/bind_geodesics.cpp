// Heat-method surface geodesics and skeleton graph distances.
#include "bindings.h"
#include "symcorr/geodesics/heat_method.h"
#include "symcorr/geodesics/skeleton_geodesics.h"

namespace symcorr::python {

void bind_geodesics(py::module_& m) {
  py::class_<HeatMethodSolver>(m, "HeatMethodSolver",
                               "Geodesic distances by the heat method, prefactored once per mesh.")
      .def(py::init([](const py::object& V, const py::object& F, double time_factor, const std::string& boundary) {
             HeatMethodOptions o;
             o.time_factor = time_factor;
             if (boundary == "average") o.boundary = HeatBoundary::Average;
             else if (boundary == "neumann") o.boundary = HeatBoundary::Neumann;
             else if (boundary == "dirichlet") o.boundary = HeatBoundary::Dirichlet;
             else throw InvalidInputError("boundary must be 'average', 'neumann' or 'dirichlet'");
             const TriangleMesh mesh = mesh_from_arrays(V, F);
             py::gil_scoped_release release;
             return new HeatMethodSolver(mesh, o);
           }),
           py::arg("vertices"), py::arg("faces"), py::arg("time_factor") = 1.0, py::arg("boundary") = "average")
      .def(
          "distance",
          [](const HeatMethodSolver& s, const std::vector<int>& sources) {
            py::gil_scoped_release release;
            return s.distance(sources);
          },
          py::arg("sources"), "Distance of every vertex to the nearest of `sources` (+inf if unreachable).")
      .def(
          "distances",
          [](const HeatMethodSolver& s, const std::vector<int>& sources) {
            py::gil_scoped_release release;
            return s.distances(sources);
          },
          py::arg("sources"), "#V × len(sources) matrix, one column per source.")
      .def_property_readonly("n_retried_columns", &HeatMethodSolver::n_retried_columns,
                             "columns solved again with a larger time step (see heat_method.h)");
  m.def(
      "skeleton_distances", [](const Skeleton& s) { return skeleton_all_pairs_distances(s); }, py::arg("skeleton"),
      "All-pairs graph distances along skeleton edges (N×N, +inf between disconnected parts).");
  m.def(
      "skeleton_shortest_path", [](const Skeleton& s, int a, int b) { return skeleton_shortest_path(s, a, b); },
      py::arg("skeleton"), py::arg("a"), py::arg("b"),
      "Node ids of a shortest skeleton path from a to b ([a] when a == b, [] when b is unreachable).");
}

}  // namespace symcorr::python
