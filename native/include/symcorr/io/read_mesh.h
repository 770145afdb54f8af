#pragma once
/// \file read_mesh.h
/// \brief Mesh file input/output preserving the file's vertex order.
/// \ingroup io

#include <string>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// \brief Read an OBJ, OFF, PLY or STL file (chosen by extension, case-insensitive)
/// with OpenMesh's parsers into a `TriangleMesh`.
///
/// Vertex *i* of the result is vertex *i* of the file (for STL, which has no
/// shared vertices, the *i*-th distinct corner position in file order).
/// Polygons are fan-triangulated; `face_polygon` maps triangles back to them.
/// Non-manifold configurations are kept as they are (no vertex duplication).
/// The result is validated with `validate_mesh`.
/// \throw IOError when the file is missing, unreadable or has an unknown extension.
/// \throw InvalidInputError when its content is unusable (see `validate_mesh`).
TriangleMesh read_mesh(const std::string& path);

/// \brief Write a mesh as OBJ, OFF, PLY (ASCII) or STL (ASCII), by extension.
/// Vertex order is written unchanged.
/// \throw IOError when the file cannot be written or the extension is unknown.
void write_mesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace symcorr
