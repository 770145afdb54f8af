#include "symcorr/skeleton/level_set_proxy.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "symcorr/core/exceptions.h"
#include "symcorr/core/topology.h"
#include "symcorr/core/validate_mesh.h"

namespace symcorr {
namespace {

void ensure_openvdb_initialized() {
  static std::once_flag flag;
  std::call_once(flag, [] { openvdb::initialize(); });
}

/// Runs `fn` in a TBB arena limited to `n_threads` (0 = default arena).
template <typename Fn>
auto run_with_threads(int n_threads, Fn&& fn) -> decltype(fn()) {
  if (n_threads <= 0) return fn();
  tbb::task_arena arena(n_threads);
  return arena.execute(std::forward<Fn>(fn));
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

struct ContourStats {
  int n_switched_diagonals = 0;  ///< quads split along the longer diagonal to keep edges manifold
};

/// volumeToMesh + triangulation + outward orientation + vertex compaction.
/// Points are returned as `origin + world position of the grid`.
TriangleMesh contour_grid(const openvdb::FloatGrid& grid, double isovalue,
                          const Eigen::Vector3d& origin, ContourStats* stats) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, tris, quads, isovalue, /*adaptivity=*/0.0,
                               /*relaxDisorientedTriangles=*/true);

  // Every edge of the polygons, to avoid quad diagonals that duplicate one.
  std::unordered_set<std::uint64_t> edges;
  edges.reserve(4 * quads.size() + 3 * tris.size() + 16);
  for (const auto& q : quads)
    for (int k = 0; k < 4; ++k) edges.insert(edge_key(q[k], q[(k + 1) % 4]));
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) edges.insert(edge_key(t[k], t[(k + 1) % 3]));

  std::vector<std::array<std::uint32_t, 3>> out;
  out.reserve(2 * quads.size() + tris.size());
  for (const auto& t : tris) out.push_back({t[0], t[1], t[2]});
  int switched = 0;
  for (const auto& q : quads) {
    const double d02 = (points[q[0]] - points[q[2]]).lengthSqr();
    const double d13 = (points[q[1]] - points[q[3]]).lengthSqr();
    bool use02 = d02 <= d13;
    const bool has02 = edges.count(edge_key(q[0], q[2])) > 0;
    const bool has13 = edges.count(edge_key(q[1], q[3])) > 0;
    if (use02 && has02 && !has13) {
      use02 = false;
      ++switched;
    } else if (!use02 && has13 && !has02) {
      use02 = true;
      ++switched;
    }
    if (use02) {
      out.push_back({q[0], q[1], q[2]});
      out.push_back({q[0], q[2], q[3]});
      edges.insert(edge_key(q[0], q[2]));
    } else {
      out.push_back({q[0], q[1], q[3]});
      out.push_back({q[1], q[2], q[3]});
      edges.insert(edge_key(q[1], q[3]));
    }
  }
  if (stats) stats->n_switched_diagonals += switched;

  // Compact referenced vertices, in order of first use (deterministic).
  std::vector<int> remap(points.size(), -1);
  int nv = 0;
  for (const auto& t : out)
    for (std::uint32_t v : t)
      if (remap[v] < 0) remap[v] = nv++;
  TriangleMesh m;
  m.V.resize(nv, 3);
  for (size_t i = 0; i < points.size(); ++i)
    if (remap[i] >= 0)
      m.V.row(remap[i]) << origin.x() + points[i].x(), origin.y() + points[i].y(),
          origin.z() + points[i].z();
  m.F.resize(static_cast<Eigen::Index>(out.size()), 3);
  double vol6 = 0.0;
  for (size_t f = 0; f < out.size(); ++f) {
    const int a = remap[out[f][0]], b = remap[out[f][1]], c = remap[out[f][2]];
    m.F.row(static_cast<Eigen::Index>(f)) << a, b, c;
    // Relative to the origin-centred points to limit cancellation.
    const Eigen::Vector3d p0(points[out[f][0]].x(), points[out[f][0]].y(), points[out[f][0]].z());
    const Eigen::Vector3d p1(points[out[f][1]].x(), points[out[f][1]].y(), points[out[f][1]].z());
    const Eigen::Vector3d p2(points[out[f][2]].x(), points[out[f][2]].y(), points[out[f][2]].z());
    vol6 += p0.dot(p1.cross(p2));
  }
  if (vol6 < 0.0)
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) std::swap(m.F(f, 1), m.F(f, 2));
  m.face_polygon.resize(out.size());
  for (size_t f = 0; f < out.size(); ++f) m.face_polygon[f] = static_cast<int>(f);
  return m;
}

/// Keeps the faces of components whose area >= ratio × the largest; compacts vertices.
TriangleMesh drop_small_components(const TriangleMesh& m, double ratio, int* n_kept, int* n_dropped) {
  const FaceComponents comps = face_components(m);
  std::vector<double> area(comps.count, 0.0);
  const Eigen::VectorXd fa = face_areas(m);
  for (int f = 0; f < m.n_faces(); ++f) area[comps.face_component[f]] += fa[f];
  const double largest = area.empty() ? 0.0 : *std::max_element(area.begin(), area.end());
  std::vector<bool> keep_comp(comps.count);
  int kept = 0;
  for (int c = 0; c < comps.count; ++c) {
    keep_comp[c] = area[c] >= ratio * largest && area[c] > 0.0;
    kept += keep_comp[c] ? 1 : 0;
  }
  *n_kept = kept;
  *n_dropped = comps.count - kept;
  if (kept == comps.count) return m;
  std::vector<int> remap(m.n_vertices(), -1);
  std::vector<int> faces;
  int nv = 0;
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!keep_comp[comps.face_component[f]]) continue;
    faces.push_back(f);
    for (int k = 0; k < 3; ++k)
      if (remap[m.F(f, k)] < 0) remap[m.F(f, k)] = nv++;
  }
  TriangleMesh out;
  out.V.resize(nv, 3);
  for (int v = 0; v < m.n_vertices(); ++v)
    if (remap[v] >= 0) out.V.row(remap[v]) = m.V.row(v);
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  out.face_polygon.resize(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) out.F(static_cast<Eigen::Index>(i), k) = remap[m.F(faces[i], k)];
    out.face_polygon[i] = static_cast<int>(i);
  }
  return out;
}

/// Mesh adapter for meshToVolume: triangles in grid index space.
struct IndexSpaceTriangles {
  const std::vector<openvdb::Vec3d>* points;
  const std::vector<openvdb::Vec3I>* tris;
  size_t polygonCount() const { return tris->size(); }
  size_t pointCount() const { return points->size(); }
  size_t vertexCount(size_t) const { return 3; }
  void getIndexSpacePoint(size_t n, size_t v, openvdb::Vec3d& pos) const {
    pos = (*points)[(*tris)[n][static_cast<int>(v)]];
  }
};

std::string count_edges_message(const TriangleMesh& m, int* n_boundary, int* n_nonmanifold) {
  *n_boundary = 0;
  *n_nonmanifold = 0;
  for (const EdgeUse& e : edge_uses(m)) {
    if (e.faces == 1) ++*n_boundary;
    if (e.faces >= 3) ++*n_nonmanifold;
  }
  std::ostringstream os;
  os << *n_boundary << " boundary and " << *n_nonmanifold << " non-manifold edges";
  return os.str();
}

}  // namespace

TriangleMesh contour_sampled_field(const SampledField& field, double isovalue) {
  ensure_openvdb_initialized();
  const Eigen::Vector3i n = field.size;
  if ((n.array() < 0).any() || static_cast<long long>(field.values.size()) !=
                                   static_cast<long long>(n.x()) * n.y() * n.z())
    throw InvalidInputError("contour_sampled_field: values.size() does not match the field size");
  if (!(field.voxel_size > 0.0) || !std::isfinite(field.voxel_size))
    throw InvalidInputError("contour_sampled_field: voxel_size must be positive and finite");
  if (field.values.empty()) return TriangleMesh{};

  // Values are stored relative to the isovalue; beyond the band they are
  // clamped and made inactive (the sign is all volumeToMesh needs there).
  const float band = static_cast<float>(3.0 * field.voxel_size);
  const float tiny = static_cast<float>(1e-4 * field.voxel_size);
  openvdb::FloatGrid grid(band);
  grid.setTransform(openvdb::math::Transform::createLinearTransform(field.voxel_size));
  grid.setGridClass(openvdb::GRID_LEVEL_SET);
  auto acc = grid.getAccessor();
  bool any_inside = false;
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        float v = static_cast<float>(field.values[field.index(i, j, k)] - isovalue);
        if (std::isnan(v)) v = band;  // NaN counts as outside
        // A sample exactly on the isovalue puts the crossings of all its edges on the sample
        // itself: coincident points and zero-area triangles. Nudge it outside.
        if (std::abs(v) < tiny) v = tiny;
        const openvdb::Coord ijk(field.first_index.x() + i, field.first_index.y() + j,
                                 field.first_index.z() + k);
        if (v < 0.0f) any_inside = true;
        if (std::abs(v) < band)
          acc.setValueOn(ijk, v);
        else if (v < 0.0f)
          acc.setValueOff(ijk, -band);
      }
  if (!any_inside) return TriangleMesh{};
  openvdb::tools::pruneLevelSet(grid.tree());
  return contour_grid(grid, 0.0, Eigen::Vector3d::Zero(), nullptr);
}

LevelSetProxy level_set_remesh(const TriangleMesh& mesh, const LevelSetOptions& opts) {
  ensure_openvdb_initialized();
  LevelSetProxy result;
  ScopedStageTimer t_input(result.timings, "input");
  // ---- options and input checks -------------------------------------------------
  if (!(opts.voxel_size_ratio > 0.0) || !std::isfinite(opts.voxel_size_ratio))
    throw InvalidInputError("level_set_remesh: voxel_size_ratio must be positive");
  if (!(opts.iso_offset_voxels >= 0.5) || !std::isfinite(opts.iso_offset_voxels))
    throw InvalidInputError("level_set_remesh: iso_offset_voxels must be >= 0.5 (got " +
                            std::to_string(opts.iso_offset_voxels) + ")");
  if (!(opts.min_component_area_ratio >= 0.0) || !std::isfinite(opts.min_component_area_ratio))
    throw InvalidInputError("level_set_remesh: min_component_area_ratio must be >= 0");
  const int nv_in = mesh.n_vertices(), nf_in = mesh.n_faces();
  if (nf_in == 0) throw InvalidInputError("level_set_remesh: the mesh has no faces");
  for (int f = 0; f < nf_in; ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      if (v < 0 || v >= nv_in) {
        std::ostringstream os;
        os << "level_set_remesh: face " << f << " refers to vertex " << v << " but the mesh has "
           << nv_in << " vertices";
        throw InvalidInputError(os.str());
      }
      if (!mesh.V.row(v).allFinite()) {
        std::ostringstream os;
        os << "level_set_remesh: vertex " << v << " (used by face " << f
           << ") has a non-finite coordinate";
        throw InvalidInputError(os.str());
      }
    }
  const double diag = bounding_box_diagonal(mesh);
  if (!(diag > 0.0))
    throw InvalidInputError("level_set_remesh: all vertices coincide (zero-size bounding box)");
  if (!std::isfinite(diag))
    throw InvalidInputError("level_set_remesh: the bounding box is too large (coordinates overflow)");
  const double eps_area = kDegenerateAreaTolerance * diag * diag;
  std::vector<openvdb::Vec3I> tris;
  tris.reserve(nf_in);
  int skipped = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int f = 0; f < nf_in; ++f) {
    if (is_degenerate_face(mesh, f, eps_area)) {
      ++skipped;
      continue;
    }
    tris.emplace_back(mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(mesh.V.row(mesh.F(f, k)).transpose());
      hi = hi.cwiseMax(mesh.V.row(mesh.F(f, k)).transpose());
    }
  }
  if (tris.empty())
    throw InvalidInputError("level_set_remesh: all " + std::to_string(nf_in) +
                            " faces are degenerate (zero area)");

  const double h = opts.voxel_size_ratio * (hi - lo).norm();
  const double iso = opts.iso_offset_voxels * h;
  // Exact distances are needed up to the iso-surface plus one voxel (the
  // exterior side of every crossing edge). meshToVolume's initial
  // voxelization is exact within sqrt(3)/2 voxel of the triangles and also
  // evaluates their 26-neighbours; it only expands the band (much slower)
  // beyond 2 voxels, so offsets <= 0.75 voxel use a 2-voxel band.
  const float band_vox = static_cast<float>(std::max(2.0, opts.iso_offset_voxels + 1.25));
  {
    const Eigen::Vector3d ext = (hi - lo) / h;
    const double nvox = (ext.x() + 2 * band_vox + 5) * (ext.y() + 2 * band_vox + 5) *
                        (ext.z() + 2 * band_vox + 5);
    if (nvox > static_cast<double>(std::min<long long>(opts.max_voxels, 2000000000LL))) {
      std::ostringstream os;
      os << "level_set_remesh: the voxel grid would have " << nvox << " voxels (max_voxels = "
         << opts.max_voxels << "); increase voxel_size_ratio";
      throw InvalidInputError(os.str());
    }
  }
  // Work in a frame centred on the box (index space = (p − origin) / h) so
  // float precision does not depend on where the mesh sits in the world.
  const Eigen::Vector3d origin = 0.5 * (lo + hi);
  std::vector<openvdb::Vec3d> pts(nv_in);
  for (int v = 0; v < nv_in; ++v) {
    const Eigen::Vector3d q = (mesh.V.row(v).transpose() - origin) / h;
    pts[v] = openvdb::Vec3d(q.x(), q.y(), q.z());
  }

  result.voxel_size = h;
  result.n_skipped_faces = skipped;

  t_input.stop();
  TriangleMesh contoured;
  ContourStats stats;
  run_with_threads(opts.n_threads, [&] {
    auto xform = openvdb::math::Transform::createLinearTransform(h);
    IndexSpaceTriangles adapter{&pts, &tris};
    openvdb::util::NullInterrupter interrupter;
    ScopedStageTimer t_dist(result.timings, "distance");
    openvdb::FloatGrid::Ptr udf = openvdb::tools::meshToVolume<openvdb::FloatGrid>(
        interrupter, adapter, *xform, band_vox, 0.0f, openvdb::tools::UNSIGNED_DISTANCE_FIELD);

    t_dist.stop();
    // ---- dense labels over the padded active bounding box ------------------------
    ScopedStageTimer t_flood(result.timings, "flood_fill");
    openvdb::CoordBBox box = udf->evalActiveVoxelBoundingBox();
    if (box.empty()) return;
    box.expand(2);
    const openvdb::Coord b0 = box.min(), dim = box.dim();
    const long long nx = dim.x(), ny = dim.y(), nz = dim.z();
    const long long ntot = nx * ny * nz;
    auto lin = [&](const openvdb::Coord& c) {
      return ((static_cast<long long>(c.z() - b0.z()) * ny) + (c.y() - b0.y())) * nx +
             (c.x() - b0.x());
    };
    // kFree voxels left after the flood fill are enclosed cavities; kBand marks
    // (afterwards) the voxels where the unsigned distance is known.
    enum : std::uint8_t { kFree = 0, kBlocked = 1, kExterior = 2, kBand = 4 };
    std::vector<std::uint8_t> label(static_cast<size_t>(ntot), kFree);
    const float isof = static_cast<float>(iso);
    for (auto it = udf->cbeginValueOn(); it; ++it) {
      if (*it > isof) continue;
      if (it.isVoxelValue()) {
        label[lin(it.getCoord())] = kBlocked;
      } else {  // an active tile (not expected from meshToVolume, handled anyway)
        openvdb::CoordBBox tb;
        it.getBoundingBox(tb);
        for (auto c = tb.begin(); c; ++c) label[lin(*c)] = kBlocked;
      }
    }
    // Flood the exterior from a corner of the padded box (6-connectivity),
    // scanline by scanline along x: the stack holds one seed per run.
    const long long sxy = nx * ny;
    std::vector<std::uint32_t> stack;
    stack.reserve(1 << 12);
    stack.push_back(0);
    while (!stack.empty()) {
      const long long id = stack.back();
      stack.pop_back();
      if (label[id] != kFree) continue;
      const long long i = id % nx, row = id - i, j = (id / nx) % ny, k = id / sxy;
      long long l = i, r = i;
      while (l > 0 && label[row + l - 1] == kFree) --l;
      while (r + 1 < nx && label[row + r + 1] == kFree) ++r;
      for (long long x = l; x <= r; ++x) label[row + x] = kExterior;
      auto scan = [&](long long nrow) {
        bool in_run = false;
        for (long long x = l; x <= r; ++x) {
          const bool free = label[nrow + x] == kFree;
          if (free && !in_run) stack.push_back(static_cast<std::uint32_t>(nrow + x));
          in_run = free;
        }
      };
      if (j > 0) scan(row - nx);
      if (j + 1 < ny) scan(row + nx);
      if (k > 0) scan(row - sxy);
      if (k + 1 < nz) scan(row + sxy);
    }

    t_flood.stop();
    // ---- signed field: exterior positive, solid (band + cavities) negative --------
    ScopedStageTimer t_sign(result.timings, "signed_field");
    const float bg = band_vox * static_cast<float>(h);
    const float tiny = 1e-4f * static_cast<float>(h);
    openvdb::FloatGrid phi(bg);
    phi.setTransform(xform);
    phi.setGridClass(openvdb::GRID_LEVEL_SET);
    auto pacc = phi.getAccessor();
    for (auto it = udf->cbeginValueOn(); it; ++it) {
      if (!it.isVoxelValue()) continue;
      const openvdb::Coord c = it.getCoord();
      const long long id = lin(c);
      const float d = *it - isof;
      float v;
      if (label[id] == kExterior)
        v = d;                  // > 0
      else if (label[id] == kBlocked)
        v = std::min(d, -tiny);  // within the offset of the soup
      else
        v = std::min(-d, -tiny);  // enclosed cavity inside the band
      pacc.setValueOn(c, v);
      label[id] |= kBand;
    }
    for (long long id = 0; id < ntot; ++id) {
      if (label[id] != kFree) continue;  // exterior, or already set in the band
      const long long i = id % nx, j = (id / nx) % ny, k = id / sxy;
      pacc.setValueOff(openvdb::Coord(b0.x() + static_cast<int>(i), b0.y() + static_cast<int>(j),
                                      b0.z() + static_cast<int>(k)),
                       -bg);
    }
    openvdb::tools::pruneLevelSet(phi.tree());
    t_sign.stop();
    ScopedStageTimer t_contour(result.timings, "contour");
    contoured = contour_grid(phi, 0.0, origin, &stats);
  });

  if (contoured.n_faces() == 0)
    throw TopologyError("level_set_remesh: no surface could be extracted (the input is too thin or "
                        "too small for voxel size " + std::to_string(h) + ")");
  result.n_repaired_edges = stats.n_switched_diagonals;
  ScopedStageTimer t_comp(result.timings, "components");
  result.mesh = drop_small_components(contoured, opts.min_component_area_ratio,
                                      &result.n_components, &result.n_dropped_components);
  int nb = 0, nn = 0;
  const std::string edge_msg = count_edges_message(result.mesh, &nb, &nn);
  t_comp.stop();
  if (nb != 0 || nn != 0)
    throw TopologyError("level_set_remesh: the extracted surface is not closed and edge-manifold (" +
                        edge_msg + ")");
  return result;
}

}  // namespace symcorr
