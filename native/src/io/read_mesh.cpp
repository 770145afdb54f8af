#include "symcorr/io/read_mesh.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <system_error>

#include "mesh_parsers.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/validate_mesh.h"
#include "symcorr/io/atomic_file.h"

namespace symcorr {
namespace {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool supported(const std::string& ext) {
  return ext == "obj" || ext == "off" || ext == "ply" || ext == "stl";
}

TriangleMesh triangulate(io_detail::PolygonSoup&& soup) {
  TriangleMesh mesh;
  const Eigen::Index nv = static_cast<Eigen::Index>(soup.points.size());
  mesh.V.resize(nv, 3);
  for (Eigen::Index i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) mesh.V(i, k) = soup.points[static_cast<size_t>(i)][k];
  size_t nt = 0;
  for (const auto& p : soup.polygons)
    if (p.size() >= 3) nt += p.size() - 2;
  if (nt > static_cast<size_t>(io_detail::kMaxElements))
    throw InvalidInputError("the polygons make " + std::to_string(nt) + " triangles, more than " +
                            std::to_string(io_detail::kMaxElements));
  mesh.F.resize(static_cast<Eigen::Index>(nt), 3);
  mesh.face_polygon.reserve(nt);
  Eigen::Index t = 0;
  for (size_t pi = 0; pi < soup.polygons.size(); ++pi) {
    const auto& p = soup.polygons[pi];
    for (size_t k = 1; k + 1 < p.size(); ++k) {
      mesh.F.row(t++) << p[0], p[k], p[k + 1];
      mesh.face_polygon.push_back(static_cast<int>(pi));
    }
  }
  return mesh;
}

}  // namespace

TriangleMesh parse_mesh(std::string_view data, const std::string& format) {
  const std::string ext = lower(format);
  if (!supported(ext))
    throw IOError("unsupported mesh format '" + format + "' (expected obj, off, ply or stl)");
  if (data.empty()) throw InvalidInputError("the file is empty");
  io_detail::PolygonSoup soup = ext == "off"   ? io_detail::parse_off(data)
                                : ext == "obj" ? io_detail::parse_obj(data)
                                : ext == "ply" ? io_detail::parse_ply(data)
                                               : io_detail::parse_stl(data);
  TriangleMesh mesh = triangulate(std::move(soup));
  validate_mesh(mesh);
  return mesh;
}

TriangleMesh read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (!supported(ext))
    throw IOError("cannot read '" + path + "': unsupported extension '" + ext +
                  "' (expected .obj, .off, .ply or .stl)");
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw IOError("cannot read '" + path + "': file does not exist");
  if (std::filesystem::is_directory(status)) throw IOError("cannot read '" + path + "': it is a directory, not a file");
  std::ifstream is(path, std::ios::binary);
  if (!is) throw IOError("cannot read '" + path + "': file is not readable (permissions?)");
  std::string data;
  is.seekg(0, std::ios::end);
  const std::streamoff size = is.tellg();
  if (size < 0) throw IOError("cannot read '" + path + "': cannot determine its size (not a regular file?)");
  data.resize(static_cast<size_t>(size));
  is.seekg(0);
  if (size > 0 && !is.read(&data[0], size)) throw IOError("cannot read '" + path + "': read failed");
  try {
    return parse_mesh(data, ext);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError("'" + path + "': " + e.what());
  }
}

void write_mesh(const std::string& path, const TriangleMesh& mesh) {
  const std::string ext = lower_extension(path);
  if (!supported(ext))
    throw IOError("cannot write '" + path + "': unsupported extension '" + ext + "'");
  AtomicFileWriter file(path);
  std::ostream& os = file.stream();
  os << std::setprecision(17);
  const int nv = mesh.n_vertices(), nf = mesh.n_faces();
  if (ext == "obj") {
    for (int i = 0; i < nv; ++i) os << "v " << mesh.V(i, 0) << ' ' << mesh.V(i, 1) << ' ' << mesh.V(i, 2) << '\n';
    for (int f = 0; f < nf; ++f)
      os << "f " << mesh.F(f, 0) + 1 << ' ' << mesh.F(f, 1) + 1 << ' ' << mesh.F(f, 2) + 1 << '\n';
  } else if (ext == "off") {
    os << "OFF\n" << nv << ' ' << nf << " 0\n";
    for (int i = 0; i < nv; ++i) os << mesh.V(i, 0) << ' ' << mesh.V(i, 1) << ' ' << mesh.V(i, 2) << '\n';
    for (int f = 0; f < nf; ++f) os << "3 " << mesh.F(f, 0) << ' ' << mesh.F(f, 1) << ' ' << mesh.F(f, 2) << '\n';
  } else if (ext == "ply") {
    os << "ply\nformat ascii 1.0\nelement vertex " << nv
       << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << nf
       << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < nv; ++i) os << mesh.V(i, 0) << ' ' << mesh.V(i, 1) << ' ' << mesh.V(i, 2) << '\n';
    for (int f = 0; f < nf; ++f) os << "3 " << mesh.F(f, 0) << ' ' << mesh.F(f, 1) << ' ' << mesh.F(f, 2) << '\n';
  } else {  // stl
    os << "solid symcorr\n";
    for (int f = 0; f < nf; ++f) {
      os << " facet normal 0 0 0\n  outer loop\n";
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.F(f, k);
        os << "   vertex " << mesh.V(v, 0) << ' ' << mesh.V(v, 1) << ' ' << mesh.V(v, 2) << '\n';
      }
      os << "  endloop\n endfacet\n";
    }
    os << "endsolid symcorr\n";
  }
  file.commit();
}

}  // namespace symcorr
