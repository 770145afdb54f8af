// STL parser (see mesh_parsers.h). Binary when the file's size is exactly 84 + 50·n bytes for the
// n its header declares (some binary files also begin with "solid"), ASCII when it begins with
// "solid", otherwise a binary file whose size is wrong: an error that says so.
#include <cstring>
#include <map>

#include "mesh_parsers.h"
#include "text_scanner.h"

namespace symcorr::io_detail {
namespace {

// Corners at the same position share one vertex, numbered in order of first appearance.
class CornerWelder {
 public:
  explicit CornerWelder(PolygonSoup& soup) : soup_(soup) {}
  int add(double x, double y, double z) {
    // -0 and +0 are the same position.
    const std::array<double, 3> key{x + 0.0, y + 0.0, z + 0.0};
    const auto it = index_.emplace(key, static_cast<int>(soup_.points.size()));
    if (it.second) soup_.points.push_back(key);
    return it.first->second;
  }

 private:
  PolygonSoup& soup_;
  std::map<std::array<double, 3>, int> index_;
};

bool starts_with_solid(std::string_view b) {
  size_t i = 0;
  while (i < b.size() && (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n')) ++i;
  return b.substr(i, 5) == "solid";
}

PolygonSoup parse_binary(std::string_view b, uint32_t n) {
  PolygonSoup soup;
  soup.polygons.reserve(n);
  CornerWelder weld(soup);
  for (uint32_t t = 0; t < n; ++t) {
    const char* rec = b.data() + 84 + 50 * static_cast<size_t>(t);
    std::vector<int> tri(3);
    for (int k = 0; k < 3; ++k) {
      float c[3];
      std::memcpy(c, rec + 12 + 12 * k, 12);
      if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
        throw InvalidInputError("triangle " + std::to_string(t) + " (byte " +
                                std::to_string(84 + 50 * static_cast<size_t>(t)) +
                                "): non-finite coordinate (NaN or infinity in the mesh data)");
      tri[k] = weld.add(c[0], c[1], c[2]);
    }
    soup.polygons.push_back(std::move(tri));
  }
  return soup;
}

PolygonSoup parse_ascii(std::string_view b) {
  TextScanner in(b, '\0');
  PolygonSoup soup;
  CornerWelder weld(soup);
  auto expect = [&](std::string_view word) {
    const std::string_view t = in.token();
    if (t != word)
      throw in.error(t.empty() ? "the file ends where '" + std::string(word) + "' was expected: truncated"
                               : "expected '" + std::string(word) + "', found '" + TextScanner::shorten(t) + "'");
  };
  bool any_solid = false;
  for (std::string_view t = in.token(); !t.empty(); t = in.token()) {
    if (t != "solid") throw in.error("expected 'solid', found '" + TextScanner::shorten(t) + "'");
    any_solid = true;
    in.rest_of_line();  // the solid's name
    for (;;) {
      const std::string_view w = in.token();
      if (w.empty()) throw in.error("the file ends inside a solid (no 'endsolid'): truncated");
      if (w == "endsolid") {
        in.rest_of_line();
        break;
      }
      if (w != "facet") throw in.error("expected 'facet' or 'endsolid', found '" + TextScanner::shorten(w) + "'");
      const size_t index = soup.polygons.size();
      auto facet = [&] { return "facet " + std::to_string(index); };
      expect("normal");
      for (int k = 0; k < 3; ++k) in.to_double(in.token(), [&] { return "normal of " + facet(); });
      expect("outer");
      expect("loop");
      std::vector<int> poly;
      for (std::string_view v = in.token(); v != "endloop"; v = in.token()) {
        if (v.empty()) throw in.error("the file ends inside " + facet() + ": truncated");
        if (v != "vertex") throw in.error("expected 'vertex' or 'endloop', found '" + TextScanner::shorten(v) + "'");
        auto what = [&](const char* axis) {
          return std::string(axis) + " of vertex " + std::to_string(poly.size()) + " of " + facet();
        };
        const double x = in.to_double(in.token(), [&] { return what("x"); });
        const double y = in.to_double(in.token(), [&] { return what("y"); });
        const double z = in.to_double(in.token(), [&] { return what("z"); });
        poly.push_back(weld.add(x, y, z));
      }
      if (poly.size() < 3) throw in.error(facet() + " has " + std::to_string(poly.size()) + " vertices (3 needed)");
      expect("endfacet");
      soup.polygons.push_back(std::move(poly));
    }
  }
  if (!any_solid) throw InvalidInputError("no 'solid' in the ASCII STL file");
  return soup;
}

}  // namespace

PolygonSoup parse_stl(std::string_view b) {
  if (b.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, b.data() + 80, 4);  // little endian on every platform we build for
    if (b.size() == 84 + 50 * static_cast<size_t>(n)) return parse_binary(b, n);
    if (!starts_with_solid(b))
      throw InvalidInputError("binary STL: the header declares " + std::to_string(n) + " triangles (" +
                              std::to_string(84 + 50 * static_cast<size_t>(n)) + " bytes), but the file has " +
                              std::to_string(b.size()) + " bytes: truncated or not an STL file");
  } else if (!starts_with_solid(b)) {
    throw InvalidInputError("binary STL: the file has " + std::to_string(b.size()) +
                            " bytes, fewer than the 84 of a header: truncated or not an STL file");
  }
  return parse_ascii(b);
}

}  // namespace symcorr::io_detail
