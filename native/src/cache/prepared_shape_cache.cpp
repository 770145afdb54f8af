#include "symcorr/cache/prepared_shape_cache.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "binary_archive.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/timer.h"
#include "symcorr/io/atomic_file.h"
#include "symcorr/io/read_mesh.h"

namespace symcorr {
namespace fs = std::filesystem;
using cache_detail::fnv1a;

namespace {

std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

template <class M>
std::uint64_t hash_matrix(const M& m, std::uint64_t h) {
  const std::uint64_t dims[2] = {static_cast<std::uint64_t>(m.rows()), static_cast<std::uint64_t>(m.cols())};
  h = fnv1a(dims, sizeof dims, h);
  return m.size() ? fnv1a(m.data(), static_cast<size_t>(m.size()) * sizeof(typename M::Scalar), h) : h;
}

template <class T>
std::uint64_t hash_vector(const std::vector<T>& v, std::uint64_t h) {
  const std::uint64_t n = v.size();
  h = fnv1a(&n, sizeof n, h);
  return v.empty() ? h : fnv1a(v.data(), v.size() * sizeof(T), h);
}

std::uint64_t hash_bools(const std::vector<bool>& v, std::uint64_t h) {
  std::vector<std::uint8_t> b(v.begin(), v.end());
  return hash_vector(b, h);
}

std::uint64_t mesh_hash(const TriangleMesh& mesh) {
  std::uint64_t h = hash_matrix(mesh.V, 1469598103934665603ull);
  h = hash_matrix(mesh.F, h);
  return hash_vector(mesh.face_polygon, h);
}

std::uint64_t skeleton_hash(const Skeleton& s) {
  std::uint64_t h = hash_matrix(s.positions, 1469598103934665603ull);
  h = hash_matrix(s.radius, h);
  h = hash_vector(s.kind, h);
  h = hash_vector(s.edges, h);
  h = hash_vector(s.vertex_node, h);
  h = hash_vector(s.node_component, h);
  return hash_bools(s.edge_is_joint, h);
}

std::string read_file_bytes(const std::string& path, bool& present) {
  std::error_code ec;
  present = fs::is_regular_file(path, ec);
  if (!present) return {};
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put_double(std::ostringstream& os, const char* name, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  os << name << '=' << buf << '\n';
}

}  // namespace

std::string prepare_options_fingerprint(const PrepareOptions& o) {
  std::ostringstream os;
  auto d = [&](const char* n, double v) { put_double(os, n, v); };
  auto i = [&](const char* n, long long v) { os << n << '=' << v << '\n'; };
  const auto& sk = o.skeleton;
  d("mcf.max_triangle_angle_deg", sk.mcf.max_triangle_angle_deg);
  d("mcf.min_edge_length_ratio", sk.mcf.min_edge_length_ratio);
  d("mcf.quality_speed_tradeoff", sk.mcf.quality_speed_tradeoff);
  i("mcf.is_medially_centered", sk.mcf.is_medially_centered);
  d("mcf.medially_centered_speed_tradeoff", sk.mcf.medially_centered_speed_tradeoff);
  d("mcf.area_variation_factor", sk.mcf.area_variation_factor);
  i("mcf.max_iterations", sk.mcf.max_iterations);
  d("cleanup.merge_length_ratio", sk.cleanup.merge_length_ratio);
  d("cleanup.spur_length_ratio", sk.cleanup.spur_length_ratio);
  d("cleanup.spur_radius_factor", sk.cleanup.spur_radius_factor);
  d("cleanup.junction_merge_factor", sk.cleanup.junction_merge_factor);
  i("cleanup.merge_junctions_after_refinement", sk.cleanup.merge_junctions_after_refinement);
  i("skeleton.proxy_mode", static_cast<int>(sk.proxy_mode));
  i("skeleton.proxy_target_vertices", sk.proxy_target_vertices);
  d("skeleton.decimation_max_aspect", sk.decimation_max_aspect);
  i("skeleton.max_hole_edges", sk.max_hole_edges);
  d("skeleton.level_set_voxel_ratio", sk.level_set_voxel_ratio);
  d("skeleton.min_component_area_ratio", sk.min_component_area_ratio);
  i("skeleton.canonical_frame", sk.canonical_frame);
  i("skeleton.max_input_vertices", sk.max_input_vertices);
  i("use_symmetry", o.use_symmetry);
  const auto& sy = o.symmetry;
  d("symmetry.similarity_tolerance", sy.similarity_tolerance);
  d("symmetry.distance_tolerance", sy.distance_tolerance);
  d("symmetry.locality_gap_ratio", sy.locality_gap_ratio);
  d("symmetry.pair_threshold", sy.pair_threshold);
  d("symmetry.axis_threshold", sy.axis_threshold);
  i("symmetry.max_recursion", sy.max_recursion);
  d("symmetry.group_score_margin", sy.group_score_margin);
  i("symmetry.axes_avoid_paired_links", sy.axes_avoid_paired_links);
  i("use_diagnosis", o.use_diagnosis);
  const auto& dg = o.diagnosis;
  i("diagnosis.components_scoping", dg.components_scoping);
  i("diagnosis.unity_adjusting", dg.unity_adjusting);
  i("diagnosis.genus_reduction", dg.genus_reduction);
  d("diagnosis.unity_length_tolerance", dg.unity_length_tolerance);
  d("diagnosis.min_scoping_core_share", dg.min_scoping_core_share);
  const auto& em = o.embedding;
  i("embedding.smacof.dimensions", em.smacof.dimensions);
  i("embedding.smacof.max_iterations", em.smacof.max_iterations);
  d("embedding.smacof.relative_tolerance", em.smacof.relative_tolerance);
  i("embedding.smacof.init", static_cast<int>(em.smacof.init));
  if (em.smacof.init == SmacofInit::Given)
    os << "embedding.smacof.initial_points=" << hex64(hash_matrix(em.smacof.initial_points, 1469598103934665603ull))
       << '\n';
  i("embedding.smacof.dense_eigen_limit", em.smacof.dense_eigen_limit);
  i("embedding.max_nodes_per_part", em.max_nodes_per_part);
  i("embedding.align_principal_axes", em.align_principal_axes);
  d("ic.sigma_ratio", o.ic.sigma_ratio);
  d("ic.p", o.ic.p);
  i("ic.max_samples", o.ic.max_samples);
  i("ic.include_degenerate", o.ic.include_degenerate);
  i("profile.bins", o.profile.bins);
  d("profile.range", o.profile.range);
  i("trunk_by_paired", o.trunk_by_paired);
  i("trunk_min_pairs", o.trunk_min_pairs);
  const auto& cf = o.canonical_form;
  i("canonical_form.samples", cf.samples);
  i("canonical_form.candidate_axes", cf.candidate_axes);
  d("canonical_form.min_volume_ratio", cf.min_volume_ratio);
  os << "canonical_form.check_samples=";
  for (int s : cf.check_samples) os << s << ',';
  os << '\n';
  d("orientation_min_chirality", o.orientation_min_chirality);
  d("orientation_component_share", o.orientation_component_share);
  return os.str();
}

std::string preparation_hash(const PrepareOptions& options, const Skeleton* given) {
  std::string prep = prepare_options_fingerprint(options);
  prep += "format=" + std::to_string(kPreparedShapeFormatVersion) + "\n";
  prep += "skeleton=" + (given ? hex64(skeleton_hash(*given)) : std::string("extracted")) + "\n";
  return hex64(fnv1a(prep.data(), prep.size()));
}

std::string prepared_shape_key(const TriangleMesh& mesh, const PrepareOptions& options, const Skeleton* given) {
  return hex64(mesh_hash(mesh)) + "-" + preparation_hash(options, given);
}

PreparedShapeCache::PreparedShapeCache(std::string directory) : directory_(std::move(directory)) {
  if (directory_.empty()) throw IOError("empty cache directory");
  std::error_code ec;
  if (fs::exists(directory_, ec) && !fs::is_directory(directory_, ec))
    throw IOError("cache '" + directory_ + "' exists and is not a directory");
  fs::create_directories(directory_, ec);
  if (!fs::is_directory(directory_, ec))
    throw IOError("cannot create cache directory '" + directory_ + "'" + (ec ? ": " + ec.message() : std::string()));
}

std::string PreparedShapeCache::path_for(const std::string& key) const {
  return (fs::path(directory_) / (key + ".symprep")).string();
}

CacheLookup PreparedShapeCache::read(const std::string& key) const {
  bool present = false;
  const std::string bytes = read_file_bytes(path_for(key), present);
  if (!present) return {};
  return deserialize_prepared_shape(bytes, key);
}

void PreparedShapeCache::write(const std::string& key, const PreparedShape& shape) const {
  const std::string bytes = serialize_prepared_shape(shape, key);
  AtomicFileWriter out(path_for(key));
  out.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.commit();
}

namespace {

// What a file looked like when its key was computed: real path, size, modification time (ns).
struct FileStamp {
  std::string real_path;
  std::uintmax_t size = 0;
  long long mtime = 0;
  bool ok = false;
};

FileStamp stamp_of(const std::string& path) {
  FileStamp st;
  std::error_code ec;
  st.real_path = fs::canonical(path, ec).string();
  if (ec) return st;
  st.size = fs::file_size(st.real_path, ec);
  if (ec) return st;
  const auto t = fs::last_write_time(st.real_path, ec);
  if (ec) return st;
  st.mtime = static_cast<long long>(t.time_since_epoch().count());
  st.ok = true;
  return st;
}

std::string stamp_line(const FileStamp& st) {
  return st.real_path + "\n" + std::to_string(st.size) + "\n" + std::to_string(st.mtime) + "\n";
}

}  // namespace

PreparedShape PreparedShapeCache::prepare_file(const std::string& path, const PrepareOptions& options,
                                               const Skeleton* given_skeleton, const std::string& name,
                                               bool* from_cache, std::string* note) const {
  validate_options(options);
  const auto start = std::chrono::steady_clock::now();
  const std::string label = name.empty() ? path : name;
  const std::string prep = preparation_hash(options, given_skeleton);
  const FileStamp st = stamp_of(path);
  const fs::path files = fs::path(directory_) / "files";
  fs::path index;
  if (st.ok) {
    index = files / (hex64(fnv1a(st.real_path.data(), st.real_path.size())) + "-" + prep + ".txt");
    bool present = false;
    const std::string text = read_file_bytes(index.string(), present);
    const std::string head = stamp_line(st);
    if (present && text.size() > head.size() && text.compare(0, head.size(), head) == 0) {
      std::string key = text.substr(head.size());
      while (!key.empty() && (key.back() == '\n' || key.back() == '\r')) key.pop_back();
      CacheLookup found = read(key);
      if (found.shape) {
        if (from_cache) *from_cache = true;
        PreparedShape s = std::move(*found.shape);
        s.name = label;
        s.timings = StageTimings{};
        s.timings.add("cache_read",
                      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        return s;
      }
    }
  }
  StageTimings read_t;
  ScopedStageTimer t_read(read_t, "read");
  const TriangleMesh mesh = read_mesh(path);
  t_read.stop();
  PreparedShape s = prepare(mesh, options, given_skeleton, label, from_cache, note);
  if (st.ok) {  // remember the file's key (best effort: a read-only cache still works, only slower)
    try {
      std::error_code ec;
      fs::create_directories(files, ec);
      AtomicFileWriter w(index.string());
      w.stream() << stamp_line(st) << prepared_shape_key(mesh, options, given_skeleton) << "\n";
      w.commit();
    } catch (const IOError&) {
    }
  }
  read_t.merge(s.timings);
  s.timings = read_t;
  return s;
}

PreparedShape PreparedShapeCache::prepare(const TriangleMesh& mesh, const PrepareOptions& options,
                                          const Skeleton* given_skeleton, const std::string& name, bool* from_cache,
                                          std::string* note) const {
  validate_options(options);
  const auto start = std::chrono::steady_clock::now();
  const std::string key = prepared_shape_key(mesh, options, given_skeleton);
  CacheLookup found = read(key);
  if (found.shape) {
    if (from_cache) *from_cache = true;
    PreparedShape s = std::move(*found.shape);
    s.name = name;
    s.timings = StageTimings{};
    s.timings.add("cache_read", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    return s;
  }
  if (note && found.present) *note = "cache entry " + path_for(key) + " " + found.message + "; prepared again";
  if (from_cache) *from_cache = false;
  PreparedShape s = prepare_shape(mesh, options, given_skeleton, name);
  write(key, s);
  return s;
}

}  // namespace symcorr
