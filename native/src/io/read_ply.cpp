// PLY parser (see mesh_parsers.h): ASCII and binary (little and big endian), any element layout;
// the `vertex` element's x, y, z and the `face` element's vertex_indices (or vertex_index) list
// are kept, every other element and property is read past.
#include <cstring>

#include "mesh_parsers.h"
#include "text_scanner.h"

namespace symcorr::io_detail {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

int type_size(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 0;
}

bool parse_type(std::string_view s, Type& t) {
  if (s == "char" || s == "int8") t = Type::Int8;
  else if (s == "uchar" || s == "uint8") t = Type::UInt8;
  else if (s == "short" || s == "int16") t = Type::Int16;
  else if (s == "ushort" || s == "uint16") t = Type::UInt16;
  else if (s == "int" || s == "int32") t = Type::Int32;
  else if (s == "uint" || s == "uint32") t = Type::UInt32;
  else if (s == "float" || s == "float32") t = Type::Float32;
  else if (s == "double" || s == "float64") t = Type::Float64;
  else return false;
  return true;
}

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool list = false;
  Type count_type = Type::UInt8;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
  long long header_line = 0;
};

enum class Format { Ascii, LittleEndian, BigEndian };

// Bounds-checked reader of binary values.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view bytes, size_t pos, bool big_endian) : b_(bytes), pos_(pos), big_(big_endian) {}
  size_t remaining() const { return b_.size() - pos_; }
  size_t position() const { return pos_; }
  bool read(Type t, double& out) {
    const int n = type_size(t);
    if (remaining() < static_cast<size_t>(n)) return false;
    unsigned char raw[8];
    std::memcpy(raw, b_.data() + pos_, n);
    pos_ += n;
    if (big_)
      for (int i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
    switch (t) {
      case Type::Int8: { int8_t v; std::memcpy(&v, raw, 1); out = v; break; }
      case Type::UInt8: { uint8_t v; std::memcpy(&v, raw, 1); out = v; break; }
      case Type::Int16: { int16_t v; std::memcpy(&v, raw, 2); out = v; break; }
      case Type::UInt16: { uint16_t v; std::memcpy(&v, raw, 2); out = v; break; }
      case Type::Int32: { int32_t v; std::memcpy(&v, raw, 4); out = v; break; }
      case Type::UInt32: { uint32_t v; std::memcpy(&v, raw, 4); out = v; break; }
      case Type::Float32: { float v; std::memcpy(&v, raw, 4); out = v; break; }
      case Type::Float64: { double v; std::memcpy(&v, raw, 8); out = v; break; }
    }
    return true;
  }

 private:
  std::string_view b_;
  size_t pos_;
  bool big_;
};

bool is_index_list(const Property& p) { return p.list && (p.name == "vertex_indices" || p.name == "vertex_index"); }

}  // namespace

PolygonSoup parse_ply(std::string_view bytes) {
  // Header: text lines up to `end_header`.
  TextScanner header(bytes, '\0');
  header.set_line_mode(true);
  if (header.rest_of_line() != "ply") throw InvalidInputError("line 1: not a PLY file (the first line must be 'ply')");
  Format format = Format::Ascii;
  bool have_format = false;
  std::vector<Element> elements;
  for (;;) {
    if (header.remaining() == 0) throw header.error("the PLY header has no 'end_header' line: truncated or not PLY");
    const long long line = header.line();
    const std::string_view kw = header.token_on_line();
    if (kw == "end_header") {
      header.skip_line();
      break;
    }
    if (kw == "format") {
      const std::string_view f = header.token_on_line();
      if (f == "ascii") format = Format::Ascii;
      else if (f == "binary_little_endian") format = Format::LittleEndian;
      else if (f == "binary_big_endian") format = Format::BigEndian;
      else throw header.error("unknown PLY format '" + TextScanner::shorten(f) + "'");
      have_format = true;
    } else if (kw == "element") {
      Element e;
      e.name = std::string(header.token_on_line());
      e.count = header.to_integer(header.token_on_line(), "count of element '" + e.name + "'", 0, kMaxElements);
      e.header_line = line;
      elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (elements.empty()) throw header.error("'property' before any 'element'");
      Property p;
      std::string_view t = header.token_on_line();
      if (t == "list") {
        p.list = true;
        if (!parse_type(header.token_on_line(), p.count_type)) throw header.error("unknown list count type");
        t = header.token_on_line();
      }
      if (!parse_type(t, p.type)) throw header.error("unknown property type '" + TextScanner::shorten(t) + "'");
      p.name = std::string(header.token_on_line());
      if (p.list && (p.count_type == Type::Float32 || p.count_type == Type::Float64))
        throw header.error("a list count must have an integer type");
      elements.back().properties.push_back(std::move(p));
    } else if (kw != "comment" && kw != "obj_info" && !kw.empty()) {
      throw header.error("unknown PLY header keyword '" + TextScanner::shorten(kw) + "'");
    }
    header.skip_line();
  }
  if (!have_format) throw InvalidInputError("the PLY header has no 'format' line");
  const size_t body = header.position();
  const long long body_line = header.line();

  PolygonSoup soup;
  bool have_vertices = false;
  long long nv_total = 0;
  for (const Element& e : elements)
    if (e.name == "vertex") nv_total = e.count;
  // Size check before anything is allocated: in ASCII every element row needs at least two bytes
  // ("0\n"), in binary at least its fixed-size properties.
  {
    double need = 0;
    for (const Element& e : elements) {
      double per = 0;
      for (const Property& p : e.properties)
        per += format == Format::Ascii ? 2.0 : static_cast<double>(type_size(p.list ? p.count_type : p.type));
      need += per * static_cast<double>(e.count);
    }
    const double have = static_cast<double>(bytes.size() - body);
    if (need > have + 1.0)
      throw InvalidInputError("the PLY header declares elements that need at least " +
                              std::to_string(static_cast<long long>(need)) + " bytes, but only " +
                              std::to_string(static_cast<long long>(have)) +
                              " follow the header: the file is truncated or its header is wrong");
  }
  TextScanner text(bytes.substr(body), '\0', body_line);
  BinaryCursor bin(bytes, body, format == Format::BigEndian);
  auto where = [&](const std::string& what) -> std::string {
    if (format == Format::Ascii) return "line " + std::to_string(text.line()) + ": " + what;
    return "byte " + std::to_string(bin.position()) + ": " + what;
  };
  text.set_line_mode(true);
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, ilist = -1;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (is_vertex && !p.list) {
        if (p.name == "x") ix = static_cast<int>(k);
        if (p.name == "y") iy = static_cast<int>(k);
        if (p.name == "z") iz = static_cast<int>(k);
      }
      if (is_face && is_index_list(p) && ilist < 0) ilist = static_cast<int>(k);
    }
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0)
        throw InvalidInputError("line " + std::to_string(e.header_line) + ": the vertex element has no x, y and z");
      soup.points.resize(static_cast<size_t>(e.count));
      have_vertices = true;
    }
    if (is_face) soup.polygons.resize(static_cast<size_t>(e.count));
    if (e.properties.empty()) continue;  // nothing to read, however many the header declares
    for (long long i = 0; i < e.count; ++i) {
      if (format == Format::Ascii) text.skip_space(true);  // blank lines between rows
      // Descriptions are built only for an error message.
      auto row = [&] { return e.name + " " + std::to_string(i) + " (of " + std::to_string(e.count) + ")"; };
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        auto what = [&] { return "'" + p.name + "' of " + row(); };
        // Scalars and list counts.
        auto read_value = [&](Type t, const auto& describe) -> double {
          double v = 0;
          if (format == Format::Ascii) {
            const std::string_view tok = text.token_on_line();
            if (tok.empty())
              throw InvalidInputError(where("expected " + describe() + ", found the end of the " +
                                            (text.remaining() == 0 ? "file: truncated" : "line")));
            v = text.to_double(tok, describe);
          } else if (!bin.read(t, v)) {
            throw InvalidInputError(where(describe() + " lies past the end of the file: the file is truncated"));
          }
          if (!std::isfinite(v))
            throw InvalidInputError(where("non-finite number for " + describe() + " (NaN or infinity)"));
          return v;
        };
        if (!p.list) {
          const double v = read_value(p.type, what);
          if (is_vertex) {
            auto& pt = soup.points[static_cast<size_t>(i)];
            if (static_cast<int>(k) == ix) pt[0] = v;
            if (static_cast<int>(k) == iy) pt[1] = v;
            if (static_cast<int>(k) == iz) pt[2] = v;
          }
          continue;
        }
        const double n = read_value(p.count_type, [&] { return "the length of " + what(); });
        if (n < 0 || n != std::floor(n) || n * type_size(p.type) > static_cast<double>(bytes.size()))
          throw InvalidInputError(where("impossible list length " + std::to_string(n) + " for " + what()));
        const bool keep = is_face && static_cast<int>(k) == ilist;
        std::vector<int>* poly = keep ? &soup.polygons[static_cast<size_t>(i)] : nullptr;
        if (keep) {
          if (n < 3) throw InvalidInputError(where("face " + std::to_string(i) + " has " +
                                                   std::to_string(static_cast<long long>(n)) +
                                                   " vertices (3 or more needed)"));
          poly->reserve(static_cast<size_t>(n));
        }
        for (long long j = 0; j < static_cast<long long>(n); ++j) {
          const double v = read_value(p.type, [&] { return "item " + std::to_string(j) + " of " + what(); });
          if (!keep) continue;
          if (v != std::floor(v) || v < 0 || v >= static_cast<double>(nv_total))
            throw InvalidInputError(where("face " + std::to_string(i) + " refers to vertex " + std::to_string(v) +
                                          ", but the file has " + std::to_string(nv_total) + " vertices"));
          poly->push_back(static_cast<int>(v));
        }
      }
      if (format == Format::Ascii) {
        if (!text.token_on_line().empty())
          throw InvalidInputError(where("more values than the header's properties for " + row()));
        text.skip_line();
      }
    }
  }
  if (!have_vertices) throw InvalidInputError("the PLY header declares no vertex element");
  return soup;
}

}  // namespace symcorr::io_detail
