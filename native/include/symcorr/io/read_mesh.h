#pragma once
/// \file read_mesh.h
/// \brief Mesh file input/output preserving the file's vertex order.
/// \ingroup io

#include <string>
#include <string_view>

#include "symcorr/core/mesh.h"

namespace symcorr {

/// \brief Read an OBJ, OFF, PLY (ASCII or binary) or STL (ASCII or binary) file, chosen by
/// extension (case-insensitive), into a `TriangleMesh`.
///
/// The parsers are the project's own and strict: coordinates are read as doubles; every count a
/// header declares is checked against the file's size before anything is allocated and against
/// what the file holds; a truncated file, a row cut short, a non-finite or overflowing number, an
/// index out of range are errors that name the line (text) or byte (binary) where they occur.
/// `#` comments are allowed anywhere in OFF and OBJ, also before OFF's keyword.
///
/// Vertex *i* of the result is vertex *i* of the file (for STL, which has no
/// shared vertices, the *i*-th distinct corner position in file order).
/// Polygons are fan-triangulated; `face_polygon` maps triangles back to them.
/// Non-manifold configurations are kept as they are (no vertex duplication).
/// The result is validated with `validate_mesh`.
/// \throw IOError when the file is missing, unreadable, a folder, or has an unknown extension.
/// \throw InvalidInputError when its content is unusable (see `validate_mesh`).
TriangleMesh read_mesh(const std::string& path);

/// \brief Parse the contents of a mesh file already in memory; `format` is "obj", "off", "ply"
/// or "stl". Same rules and errors as `read_mesh` (without the path in the messages).
TriangleMesh parse_mesh(std::string_view data, const std::string& format);

/// \brief Write a mesh as OBJ, OFF, PLY (ASCII) or STL (ASCII), by extension, with 17
/// significant digits (doubles round-trip exactly). Vertex order is written unchanged. The file
/// appears whole or not at all (`AtomicFileWriter`): a failed write leaves an earlier file as it was.
/// \throw IOError when the file cannot be written or the extension is unknown.
void write_mesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace symcorr
