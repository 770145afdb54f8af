// Procedural test shapes (the project's own fixtures), for Python tests, the Blender tests and the demo.
#include "bindings.h"
#include "symcorr/shapes/procedural.h"

namespace symcorr::python {
namespace {

py::tuple arrays(const TriangleMesh& m) {
  return py::make_tuple(RowMatrixX3d(m.V), Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>(m.F));
}

}  // namespace

void bind_shapes(py::module_& m) {
  m.def(
      "make_shape",
      [](const std::string& name, double voxel_size, int limbs) {
        if (!(voxel_size >= 0.005 && voxel_size <= 0.2))
          throw InvalidInputError("voxel_size must lie in [0.005, 0.2]");
        ShapeOptions o;
        o.voxel_size = voxel_size;
        TriangleMesh mesh;
        {
          py::gil_scoped_release release;
          if (name == "quadruped") mesh = make_quadruped(o);
          else if (name == "humanoid") mesh = make_humanoid(o);
          else if (name == "humanoid_feet") mesh = make_humanoid_with_feet(o);
          else if (name == "octopus") mesh = make_octopus(limbs > 0 ? limbs : 8, o);
          else if (name == "limbed") mesh = make_limbed_body(limbs > 0 ? limbs : 4, 0.7, o);
          else if (name == "torus") mesh = make_torus(0.5, 0.16, o);
          else if (name == "double_torus") mesh = make_double_torus(o);
          else if (name == "stick") mesh = make_stick(1.6, 0.08, o);
          else if (name == "hedgehog") mesh = make_hedgehog(limbs > 0 ? limbs : 30, o);
          else
            throw InvalidInputError("unknown shape '" + name +
                                    "' (quadruped, humanoid, humanoid_feet, octopus, limbed, torus, double_torus, stick, hedgehog)");
        }
        return arrays(mesh);
      },
      py::arg("name"), py::arg("voxel_size") = 0.02, py::arg("limbs") = 0,
      "Generated closed test shape as (vertices, faces): quadruped, humanoid, humanoid_feet, octopus, limbed, torus, "
      "double_torus, stick, hedgehog. `limbs` sets the leg count of octopus / limbed and the spike count of hedgehog.");
}

}  // namespace symcorr::python
