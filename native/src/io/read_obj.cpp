// OBJ parser (see mesh_parsers.h): `v` rows (extra w or colour values ignored) and `f` rows with
// `i`, `i/t`, `i//n` or `i/t/n` corners, negative indices counting back from the last vertex.
// Every other statement (vt, vn, o, g, s, usemtl, mtllib, l, p, ...) is skipped.
#include "mesh_parsers.h"
#include "text_scanner.h"

namespace symcorr::io_detail {

PolygonSoup parse_obj(std::string_view text) {
  TextScanner in(text, '#');
  PolygonSoup soup;
  std::vector<long long> face_line;
  in.set_line_mode(true);
  while (!in.at_end()) {
    const std::string_view kw = in.token_on_line();
    if (kw == "v") {
      const size_t index = soup.points.size() + 1;
      auto name = [&](const char* axis) { return std::string(axis) + " of vertex " + std::to_string(index); };
      std::array<double, 3> p{};
      p[0] = in.to_double(in.token_on_line(), [&] { return name("x"); });
      p[1] = in.to_double(in.token_on_line(), [&] { return name("y"); });
      p[2] = in.to_double(in.token_on_line(), [&] { return name("z"); });
      soup.points.push_back(p);
    } else if (kw == "f") {
      std::vector<int> poly;
      const long long count = static_cast<long long>(soup.points.size());
      for (std::string_view c = in.token_on_line(); !c.empty(); c = in.token_on_line()) {
        const std::string_view index = c.substr(0, c.find('/'));
        auto what = [&] {
          return "corner " + std::to_string(poly.size() + 1) + " of face " + std::to_string(soup.polygons.size() + 1);
        };
        long long v = in.to_integer(index, what, -kMaxElements, kMaxElements);
        if (v == 0) throw in.error(what() + " has index 0 (OBJ indices start at 1)");
        if (v < 0) {
          if (-v > count)
            throw in.error(what() + " refers to vertex " + std::to_string(v) + ", but only " + std::to_string(count) +
                           " vertices precede it");
          v = count + v;
        } else {
          v -= 1;
        }
        poly.push_back(static_cast<int>(v));
      }
      if (poly.size() < 3)
        throw in.error("face " + std::to_string(soup.polygons.size() + 1) + " has " + std::to_string(poly.size()) +
                       " vertices (3 or more needed)");
      soup.polygons.push_back(std::move(poly));
      face_line.push_back(in.line());
    }
    in.skip_line();
  }
  // Positive indices may refer to vertices listed later in the file: check once all are read.
  const long long nv = static_cast<long long>(soup.points.size());
  for (size_t f = 0; f < soup.polygons.size(); ++f)
    for (int v : soup.polygons[f])
      if (v >= nv)
        throw InvalidInputError("line " + std::to_string(face_line[f]) + ": face " + std::to_string(f + 1) +
                                " refers to vertex " + std::to_string(v + 1) + ", but the file has " +
                                std::to_string(nv) + " vertices");
  return soup;
}

}  // namespace symcorr::io_detail
