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
using cache_detail::ArchiveError;
using cache_detail::ArchiveReader;
using cache_detail::ArchiveWriter;
using cache_detail::fnv1a;

namespace {

constexpr char kMagic[8] = {'S', 'Y', 'M', 'C', 'P', 'R', 'E', 'P'};
#ifndef SYMCORR_VERSION_STRING
#define SYMCORR_VERSION_STRING "unknown"
#endif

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

// --- payload ---------------------------------------------------------------------------------

void put(ArchiveWriter& w, const StageTimings& t) {
  w.size(t.entries.size());
  for (const auto& [name, ms] : t.entries) {
    w.string(name);
    w.pod(ms);
  }
}
void get(ArchiveReader& r, StageTimings& t) {
  const size_t n = r.size(16);
  t.entries.clear();
  for (size_t i = 0; i < n; ++i) {
    std::string name = r.string();
    t.entries.emplace_back(std::move(name), r.pod<double>());
  }
}

void put(ArchiveWriter& w, const Skeleton& s) {
  w.matrix(s.positions);
  w.matrix(s.radius);
  w.vec(s.kind);
  w.vec(s.edges);
  w.vec(s.vertex_node);
  w.vec(s.node_component);
  w.bools(s.edge_is_joint);
}
void get(ArchiveReader& r, Skeleton& s) {
  r.matrix(s.positions);
  r.matrix(s.radius);
  s.kind = r.vec<NodeKind>();
  s.edges = r.vec<std::array<int, 2>>();
  s.vertex_node = r.vec<int>();
  s.node_component = r.vec<int>();
  s.edge_is_joint = r.bools();
}

void put(ArchiveWriter& w, const SymmetryInfo& s) {
  w.size(s.links.size());
  for (const auto& l : s.links) {
    w.pod(l.from);
    w.pod(l.to);
    w.vec(l.nodes);
    w.vec(l.edges);
    w.vec(l.arc);
    w.pod(l.length);
  }
  w.matrix(s.node_score);
  w.vec(s.link_score);
  w.vec(s.link_pairs);
  w.nested(s.axes);
  w.vec(s.pairs);
  w.vec(s.partner);
  w.vec(s.symmetry_core);
  w.nested(s.groups);
  w.vec(s.group_of);
  w.boolean(s.symmetry_found);
}
void get(ArchiveReader& r, SymmetryInfo& s) {
  s.links.resize(r.size(40));
  for (auto& l : s.links) {
    l.from = r.pod<int>();
    l.to = r.pod<int>();
    l.nodes = r.vec<int>();
    l.edges = r.vec<int>();
    l.arc = r.vec<double>();
    l.length = r.pod<double>();
  }
  r.matrix(s.node_score);
  s.link_score = r.vec<double>();
  s.link_pairs = r.vec<SymmetricLinkPair>();
  s.axes = r.nested<int>();
  s.pairs = r.vec<std::array<int, 2>>();
  s.partner = r.vec<int>();
  s.symmetry_core = r.vec<int>();
  s.groups = r.nested<int>();
  s.group_of = r.vec<int>();
  s.symmetry_found = r.boolean();
}

void put(ArchiveWriter& w, const StructureInfo& s) {
  w.nested(s.core_paths);
  w.vec(s.core_nodes);
  w.vec(s.core_of);
  w.vec(s.trunk_distance);
  w.bools(s.weak_edge);
  w.vec(s.weak_connecters);
  w.vec(s.critical_nodes);
  w.vec(s.gluing_points);
  w.vec(s.part);
  w.pod(s.n_parts);
  w.vec(s.promoted);
}
void get(ArchiveReader& r, StructureInfo& s) {
  s.core_paths = r.nested<int>();
  s.core_nodes = r.vec<int>();
  s.core_of = r.vec<int>();
  s.trunk_distance = r.vec<double>();
  s.weak_edge = r.bools();
  s.weak_connecters = r.vec<std::array<int, 2>>();
  s.critical_nodes = r.vec<int>();
  s.gluing_points = r.vec<int>();
  s.part = r.vec<int>();
  s.n_parts = r.pod<int>();
  s.promoted = r.vec<int>();
}

void put(ArchiveWriter& w, const SkeletonEmbedding& e) {
  w.matrix(e.positions);
  w.vec(e.part);
  w.pod(e.n_parts);
  w.vec(e.part_size);
  w.vec(e.part_landmarks);
  w.vec(e.part_stress);
  w.vec(e.part_normalized_stress);
  w.vec(e.part_iterations);
  w.bools(e.part_converged);
  put(w, e.timings);
  w.pod(e.total_ms);
}
void get(ArchiveReader& r, SkeletonEmbedding& e) {
  r.matrix(e.positions);
  e.part = r.vec<int>();
  e.n_parts = r.pod<int>();
  e.part_size = r.vec<int>();
  e.part_landmarks = r.vec<int>();
  e.part_stress = r.vec<double>();
  e.part_normalized_stress = r.vec<double>();
  e.part_iterations = r.vec<int>();
  e.part_converged = r.bools();
  get(r, e.timings);
  e.total_ms = r.pod<double>();
}

void put(ArchiveWriter& w, const IntersectionConfiguration& ic) {
  const auto p = ic.parts();
  w.pod(p.options.sigma_ratio);
  w.pod(p.options.p);
  w.pod(p.options.max_samples);
  w.boolean(p.options.include_degenerate);
  w.pod(p.points);
  w.pod(p.samples);
  w.pod(p.area);
  w.pod(p.sigma);
  w.vec(p.pair_distances);
  w.vec(p.table);
}
std::shared_ptr<IntersectionConfiguration> get_ic(ArchiveReader& r) {
  IntersectionConfiguration::Parts p;
  p.options.sigma_ratio = r.pod<double>();
  p.options.p = r.pod<double>();
  p.options.max_samples = r.pod<int>();
  p.options.include_degenerate = r.boolean();
  p.points = r.pod<int>();
  p.samples = r.pod<int>();
  p.area = r.pod<double>();
  p.sigma = r.pod<double>();
  p.pair_distances = r.vec<double>();
  p.table = r.vec<double>();
  return std::make_shared<IntersectionConfiguration>(IntersectionConfiguration::restore(std::move(p)));
}

void put(ArchiveWriter& w, const PreparedShape& s) {
  w.string(s.name);
  w.matrix(s.mesh.V);
  w.matrix(s.mesh.F);
  w.vec(s.mesh.face_polygon);
  put(w, s.skeleton);
  w.vec(s.features);
  w.vec(s.feature_of_node);
  put(w, s.symmetry);
  put(w, s.structure);
  put(w, s.embedding);
  w.vec(s.centricity);
  w.vec(s.trunk);
  w.pod(s.core_share);
  w.vec(s.closest_junction);
  w.vec(s.partner);
  w.vec(s.symmetry_core);
  w.vec(s.group);
  w.vec(s.core_feature);
  w.matrix(s.path_length);
  w.matrix(s.path_radius);
  w.vec(s.part);
  w.vec(s.part_share);
  w.matrix(s.distance_profile);
  w.boolean(static_cast<bool>(s.ic));
  if (s.ic) put(w, *s.ic);
  w.vec(s.handedness);
  w.bools(s.orientation_node);
  w.vec(s.root_handedness);
  w.boolean(s.canonical_form_decided);
  w.boolean(s.oriented);
  w.boolean(s.orientation_flipped);
  w.size(s.messages.size());
  for (const auto& m : s.messages) w.string(m);
  put(w, s.timings);
}

void get(ArchiveReader& r, PreparedShape& s) {
  s.name = r.string();
  r.matrix(s.mesh.V);
  r.matrix(s.mesh.F);
  s.mesh.face_polygon = r.vec<int>();
  get(r, s.skeleton);
  s.features = r.vec<FeatureNode>();
  s.feature_of_node = r.vec<int>();
  get(r, s.symmetry);
  get(r, s.structure);
  get(r, s.embedding);
  s.centricity = r.vec<double>();
  s.trunk = r.vec<double>();
  s.core_share = r.pod<double>();
  s.closest_junction = r.vec<int>();
  s.partner = r.vec<int>();
  s.symmetry_core = r.vec<int>();
  s.group = r.vec<int>();
  s.core_feature = r.vec<int>();
  r.matrix(s.path_length);
  r.matrix(s.path_radius);
  s.part = r.vec<int>();
  s.part_share = r.vec<double>();
  r.matrix(s.distance_profile);
  if (r.boolean()) s.ic = get_ic(r);
  s.handedness = r.vec<double>();
  s.orientation_node = r.bools();
  s.root_handedness = r.vec<double>();
  s.canonical_form_decided = r.boolean();
  s.oriented = r.boolean();
  s.orientation_flipped = r.boolean();
  s.messages.resize(r.size(8));
  for (auto& m : s.messages) m = r.string();
  get(r, s.timings);
}

// The sizes the matching code indexes by: a payload that passes the checksum but does not fit
// together (written by a buggy or foreign program) is refused rather than read out of bounds.
void check_consistent(const PreparedShape& s) {
  const size_t nv = static_cast<size_t>(s.mesh.n_vertices()), nn = static_cast<size_t>(s.skeleton.n_nodes());
  const size_t nf = s.features.size();
  auto fail = [](const char* what) { throw ArchiveError(std::string("inconsistent entry: ") + what); };
  if (s.skeleton.vertex_node.size() != nv) fail("vertex map");
  if (static_cast<size_t>(s.skeleton.radius.size()) != nn || s.skeleton.kind.size() != nn) fail("skeleton nodes");
  for (int v : s.skeleton.vertex_node)
    if (v < -1 || v >= static_cast<int>(nn)) fail("vertex map");
  for (const auto& e : s.skeleton.edges)
    if (e[0] < 0 || e[1] < 0 || e[0] >= static_cast<int>(nn) || e[1] >= static_cast<int>(nn)) fail("skeleton edges");
  for (int i = 0; i < s.mesh.n_faces(); ++i)
    for (int k = 0; k < 3; ++k)
      if (s.mesh.F(i, k) < 0 || s.mesh.F(i, k) >= static_cast<int>(nv)) fail("faces");
  if (s.feature_of_node.size() != nn) fail("feature map");
  for (const auto& f : s.features)
    if (f.node < 0 || f.node >= static_cast<int>(nn) || f.surface_vertex < -1 || f.surface_vertex >= static_cast<int>(nv))
      fail("features");
  for (const auto* v : {&s.centricity, &s.trunk, &s.part_share})
    if (v->size() != nf) fail("per-feature measures");
  for (const auto* v : {&s.closest_junction, &s.partner, &s.symmetry_core, &s.group, &s.core_feature, &s.part})
    if (v->size() != nf) fail("per-feature ids");
  for (const auto* m : {&s.path_length, &s.path_radius})
    if (m->rows() != static_cast<Eigen::Index>(nf) || m->cols() != static_cast<Eigen::Index>(nf)) fail("path tables");
  if (s.handedness.size() != nf * nf * nf || s.root_handedness.size() != nf * nf * nf) fail("handedness");
  if (s.orientation_node.size() != nf) fail("orientation nodes");
  if (s.ic && s.ic->size() != static_cast<int>(nf)) fail("fuzzy-geodesic table");
  if (s.embedding.positions.rows() != static_cast<Eigen::Index>(nn)) fail("embedding");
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
  i("canonical_form.max_decided_axis", cf.max_decided_axis);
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

std::string serialize_prepared_shape(const PreparedShape& shape, const std::string& key) {
  ArchiveWriter payload;
  put(payload, shape);
  ArchiveWriter w;
  w.raw(kMagic, sizeof kMagic);
  w.pod<std::int32_t>(kPreparedShapeFormatVersion);
  w.string(SYMCORR_VERSION_STRING);
  w.string(key);
  w.size(payload.bytes().size());
  w.raw(payload.bytes().data(), payload.bytes().size());
  w.pod<std::uint64_t>(fnv1a(payload.bytes().data(), payload.bytes().size()));
  return std::string(w.bytes().begin(), w.bytes().end());
}

CacheLookup deserialize_prepared_shape(const std::string& bytes, const std::string& expected_key) {
  CacheLookup out;
  out.present = true;
  try {
    ArchiveReader r(bytes.data(), bytes.size());
    if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
      out.message = "not a symcorr prepared-shape file";
      return out;
    }
    for (size_t k = 0; k < sizeof kMagic; ++k) r.pod<char>();
    const int version = r.pod<std::int32_t>();
    const std::string library = r.string();
    if (version != kPreparedShapeFormatVersion) {
      out.message = "written in format " + std::to_string(version) + " by symcorr " + library + " (this is format " +
                    std::to_string(kPreparedShapeFormatVersion) + ")";
      return out;
    }
    const std::string key = r.string();
    if (key != expected_key) {
      out.message = "holds another shape or other options (key " + key + ")";
      return out;
    }
    const size_t n = r.size(1);
    const char* payload = bytes.data() + (bytes.size() - r.left());
    ArchiveReader body(payload, n);
    for (size_t k = 0; k < n; ++k) r.pod<char>();
    const auto checksum = r.pod<std::uint64_t>();
    if (checksum != fnv1a(payload, n)) {
      out.message = "corrupted (checksum mismatch)";
      return out;
    }
    if (r.left() != 0) {
      out.message = "corrupted (trailing bytes)";
      return out;
    }
    PreparedShape shape;
    get(body, shape);
    if (body.left() != 0) throw ArchiveError("payload longer than its fields");
    check_consistent(shape);
    out.shape = std::move(shape);
  } catch (const ArchiveError& e) {
    out.message = std::string("corrupted (") + e.what() + ")";
  } catch (const Error& e) {
    out.message = std::string("corrupted (") + e.what() + ")";
  } catch (const std::bad_alloc&) {
    out.message = "corrupted (an impossible size)";
  }
  return out;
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
