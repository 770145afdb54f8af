#pragma once
// Shared declarations of the pybind11 binding files (one bind_<stage>.cpp per stage).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/mesh.h"
#include "symcorr/core/progress.h"

namespace symcorr::python {

namespace py = pybind11;

/// Builds a TriangleMesh from numpy arrays (V: n×3 float, F: m×3 or m×k int),
/// raising ValueError (InvalidInputError) on wrong shapes.
TriangleMesh mesh_from_arrays(const py::object& vertices, const py::object& faces);

/// A file path given as `str` or any `os.PathLike` (`pathlib.Path`); anything else is a
/// `TypeError` that names the argument.
std::string path_from(const py::object& path, const char* argument = "path");

/// The progress callback given to a native stage: checks for a pending signal (Ctrl-C) at every
/// report — also when `progress` is None — so that KeyboardInterrupt stops the stage, then calls
/// `progress(stage, fraction)` when it is a callable.
ProgressCallback progress_from(const py::object& progress);

void bind_core(py::module_& m);
void bind_io(py::module_& m);
void bind_skeleton(py::module_& m);
void bind_geodesics(py::module_& m);
void bind_match(py::module_& m);
void bind_shapes(py::module_& m);
void bind_transfer(py::module_& m);
void bind_dense(py::module_& m);

}  // namespace symcorr::python
