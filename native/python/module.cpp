// The `symcorr._native` extension module: one PYBIND11_MODULE calling bind_<stage>().
#include "bindings.h"

PYBIND11_MODULE(_native, m) {
  m.doc() = "symcorr native core (C++): mesh I/O, skeletons, geodesics";
  symcorr::python::bind_core(m);
  symcorr::python::bind_io(m);
  symcorr::python::bind_skeleton(m);
  symcorr::python::bind_geodesics(m);
  symcorr::python::bind_match(m);
  symcorr::python::bind_shapes(m);
  symcorr::python::bind_transfer(m);
  symcorr::python::bind_dense(m);
}
