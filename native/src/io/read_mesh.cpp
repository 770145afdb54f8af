#include "symcorr/io/read_mesh.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/validate_mesh.h"

namespace symcorr {
namespace {

using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;
using OpenMesh::IO::BaseImporter;

// Importer that records the file's vertices and polygons exactly as the
// parser sees them: no topology, so nothing is duplicated or dropped.
class RawImporter : public BaseImporter {
 public:
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<int>> polygons;

  VertexHandle add_vertex(const OpenMesh::Vec3f& p) override { return push(p[0], p[1], p[2]); }
  VertexHandle add_vertex(const OpenMesh::Vec3d& p) override { return push(p[0], p[1], p[2]); }
  VertexHandle add_vertex() override { return push(0, 0, 0); }
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(const VHandles& idx) override {
    std::vector<int> poly;
    poly.reserve(idx.size());
    for (const auto& vh : idx) poly.push_back(vh.idx());
    polygons.push_back(std::move(poly));
    return FaceHandle(static_cast<int>(polygons.size()) - 1);
  }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_point(VertexHandle vh, const OpenMesh::Vec3f& p) override {
    if (vh.idx() >= 0 && vh.idx() < static_cast<int>(points.size()))
      points[vh.idx()] = {double(p[0]), double(p[1]), double(p[2])};
  }
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3d&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec4f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_status(VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4f&) override {}
  void set_status(FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}
  size_t n_vertices() const override { return points.size(); }
  size_t n_faces() const override { return polygons.size(); }
  size_t n_edges() const override { return 0; }

 private:
  VertexHandle push(double x, double y, double z) {
    points.push_back({x, y, z});
    return VertexHandle(static_cast<int>(points.size()) - 1);
  }
};

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool supported(const std::string& ext) {
  return ext == "obj" || ext == "off" || ext == "ply" || ext == "stl";
}

// ASCII files: OpenMesh's parsers silently drop or misread non-finite numbers
// ("nan", "inf"), which then shows up as a confusing index error. Find them first.
void reject_nonfinite_tokens(const std::string& path, const std::string& ext) {
  std::ifstream is(path, std::ios::binary);
  std::string head(5, '\0');
  is.read(&head[0], 5);
  std::string lower = head;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "stl" && lower != "solid") return;  // binary STL: values checked after parsing
  is.clear();
  is.seekg(0);
  std::string line;
  long long line_no = 0;
  bool ply_binary = false;
  while (std::getline(is, line)) {
    ++line_no;
    if (ext == "ply" && line.rfind("format binary", 0) == 0) ply_binary = true;
    if (ext == "ply" && line.rfind("end_header", 0) == 0 && ply_binary) return;
    if (line_no > 50000000) return;
    std::istringstream ls(line);
    std::string tok;
    while (ls >> tok) {
      std::string t = tok;
      std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
      if (!t.empty() && (t[0] == '+' || t[0] == '-')) t = t.substr(1);
      if (t == "nan" || t == "inf" || t == "infinity" || t.rfind("nan(", 0) == 0)
        throw InvalidInputError("'" + path + "' line " + std::to_string(line_no) + ": non-finite number '" + tok +
                                "' (NaN or infinity in the mesh data)");
    }
  }
}

}  // namespace

TriangleMesh read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (!supported(ext))
    throw IOError("cannot read '" + path + "': unsupported extension '" + ext +
                  "' (expected .obj, .off, .ply or .stl)");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw IOError("cannot read '" + path + "': file does not exist or is not readable");
    if (probe.peek() == std::ifstream::traits_type::eof())
      throw InvalidInputError("cannot read '" + path + "': file is empty");
  }
  reject_nonfinite_tokens(path, ext);
  RawImporter importer;
  OpenMesh::IO::Options opt;
  omerr().disable();
  omlog().disable();
  omout().disable();
  bool ok = false;
  try {
    ok = OpenMesh::IO::IOManager().read(path, importer, opt);
  } catch (const std::exception& e) {
    throw IOError("cannot parse '" + path + "': " + e.what());
  }
  if (!ok && importer.points.empty())
    throw IOError("cannot parse '" + path + "' as " + ext + " (malformed or truncated file)");

  TriangleMesh mesh;
  const int nv = static_cast<int>(importer.points.size());
  mesh.V.resize(nv, 3);
  for (int i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) mesh.V(i, k) = importer.points[i][k];
  size_t nt = 0;
  for (const auto& p : importer.polygons)
    if (p.size() >= 3) nt += p.size() - 2;
  mesh.F.resize(static_cast<Eigen::Index>(nt), 3);
  mesh.face_polygon.reserve(nt);
  Eigen::Index t = 0;
  for (size_t pi = 0; pi < importer.polygons.size(); ++pi) {
    const auto& p = importer.polygons[pi];
    for (size_t k = 1; k + 1 < p.size(); ++k) {
      mesh.F.row(t++) << p[0], p[k], p[k + 1];
      mesh.face_polygon.push_back(static_cast<int>(pi));
    }
  }
  try {
    validate_mesh(mesh);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError("'" + path + "': " + e.what());
  }
  return mesh;
}

void write_mesh(const std::string& path, const TriangleMesh& mesh) {
  const std::string ext = lower_extension(path);
  if (!supported(ext))
    throw IOError("cannot write '" + path + "': unsupported extension '" + ext + "'");
  std::ofstream os(path);
  if (!os) throw IOError("cannot write '" + path + "': cannot open for writing");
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
       << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << nf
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
  if (!os) throw IOError("cannot write '" + path + "': write failed (disk full?)");
}

}  // namespace symcorr
