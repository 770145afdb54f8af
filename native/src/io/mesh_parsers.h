#pragma once
/// \file mesh_parsers.h
/// \brief The project's own strict parsers of OFF, OBJ, PLY and STL contents (private to io).
///
/// Why our own: a batch over thousands of assets needs every bad file to fail with one true
/// message. The parsers read doubles, check every count a header declares against what the file
/// holds (and against the file's size before anything is allocated), and name the line (text) or
/// byte offset (binary) of the first problem. They only read; topology is checked afterwards by
/// `validate_mesh`.

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace symcorr::io_detail {

/// Vertices and polygons exactly as the file lists them.
struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<int>> polygons;
};

/// Largest vertex or face count a file may declare (indices are `int`).
constexpr long long kMaxElements = 2147483647LL;

PolygonSoup parse_off(std::string_view text);
PolygonSoup parse_obj(std::string_view text);
PolygonSoup parse_ply(std::string_view bytes);
/// ASCII or binary STL; corners at the same position become one vertex, in order of appearance.
PolygonSoup parse_stl(std::string_view bytes);

}  // namespace symcorr::io_detail
