// OFF parser (see mesh_parsers.h). Accepts the keyword variants [ST][C][N][n]OFF with extra
// per-vertex or per-face values at the end of a row, '#' comments anywhere (also before the
// keyword) and files whose first line is the counts line without a keyword.
#include <algorithm>
#include <cctype>

#include "mesh_parsers.h"
#include "text_scanner.h"

namespace symcorr::io_detail {
namespace {

bool is_keyword(std::string_view t) { return t.size() >= 3 && t.substr(t.size() - 3) == "OFF"; }

std::string upper(std::string_view t) {
  std::string s(t);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

}  // namespace

PolygonSoup parse_off(std::string_view text) {
  TextScanner in(text, '#');
  std::string_view tok = in.token();
  if (tok.empty()) throw in.error("no OFF header (the file holds only comments or blanks)");
  if (is_keyword(tok)) {
    const std::string kw(tok);
    if (kw.find('4') != std::string::npos) throw in.error("4-dimensional OFF ('" + kw + "') is not supported");
    std::string_view next = in.token_on_line();
    if (upper(next) == "BINARY")
      throw in.error("binary OFF is not supported; save the mesh as ASCII OFF, OBJ, PLY or STL");
    if (kw.size() >= 4 && kw[kw.size() - 4] == 'n') {
      const long long dim = in.to_integer(next.empty() ? in.token() : next, "dimension of nOFF", 0, 1 << 20);
      if (dim != 3) throw in.error("nOFF of dimension " + std::to_string(dim) + " is not supported (3 needed)");
      next = {};
    }
    tok = next.empty() ? in.token() : next;  // the counts may follow the keyword on its line
  }
  // The counts: vertices, faces and (optionally) edges.
  const long long nv = in.to_integer(tok, "vertex count in the header", 0, kMaxElements);
  const long long nf = in.to_integer(in.token(), "face count in the header", 0, kMaxElements);
  in.token_on_line();  // edge count, unused and optional
  in.skip_line();
  if (nv == 0) throw in.error("the header declares 0 vertices: there is no mesh in this file");
  // Every vertex row needs at least "0 0 0\n" and every face row "3 0 0 0\n": refuse counts the
  // file cannot hold before allocating anything.
  const double need = 6.0 * static_cast<double>(nv) + 8.0 * static_cast<double>(nf) - 1.0;
  if (need > static_cast<double>(in.remaining()))
    throw in.error("the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, which need at least " + std::to_string(static_cast<long long>(need)) +
                   " bytes, but only " + std::to_string(in.remaining()) +
                   " follow: the file is truncated or its header is wrong");
  PolygonSoup soup;
  soup.points.resize(static_cast<size_t>(nv));
  for (long long i = 0; i < nv; ++i) {
    auto& p = soup.points[static_cast<size_t>(i)];
    auto name = [&](const char* axis) { return std::string(axis) + " of vertex " + std::to_string(i); };
    p[0] = in.to_double(in.token(), [&] {
      return name("x") + " (the header declares " + std::to_string(nv) + " vertices)";
    });
    in.set_line_mode(true);
    p[1] = in.to_double(in.token_on_line(), [&] { return name("y"); });
    p[2] = in.to_double(in.token_on_line(), [&] { return name("z"); });
    in.set_line_mode(false);
    in.skip_line();  // colour, normal or texture values
  }
  soup.polygons.resize(static_cast<size_t>(nf));
  for (long long f = 0; f < nf; ++f) {
    const long long n = in.to_integer(in.token(), [&] {
      return "vertex count of face " + std::to_string(f) + " (the header declares " + std::to_string(nf) +
             " faces after " + std::to_string(nv) + " vertices)";
    }, 0, kMaxElements);
    if (n < 3) throw in.error("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices (3 or more needed)");
    if (static_cast<size_t>(n) > in.remaining())
      throw in.error("face " + std::to_string(f) + " declares " + std::to_string(n) +
                     " vertices, more than the rest of the file can hold: truncated");
    auto& poly = soup.polygons[static_cast<size_t>(f)];
    poly.resize(static_cast<size_t>(n));
    in.set_line_mode(true);
    for (long long k = 0; k < n; ++k) {
      const long long v = in.to_integer(in.token_on_line(), [&] {
        return "vertex " + std::to_string(k) + " of face " + std::to_string(f);
      }, -kMaxElements, kMaxElements);
      if (v < 0 || v >= nv)
        throw in.error("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + ", but the file has " +
                       std::to_string(nv) + " vertices (0 to " + std::to_string(nv - 1) + ")");
      poly[static_cast<size_t>(k)] = static_cast<int>(v);
    }
    in.set_line_mode(false);
    in.skip_line();  // colour values
  }
  return soup;
}

}  // namespace symcorr::io_detail
