// The bytes of a prepared-shape cache entry: header, payload (every field of PreparedShape) and
// checksum (cache/prepared_shape_cache.h); reading checks every length and the sizes the engine
// indexes by.
#include <cstring>

#include "binary_archive.h"
#include "symcorr/cache/prepared_shape_cache.h"
#include "symcorr/core/exceptions.h"

namespace symcorr {
using cache_detail::ArchiveError;
using cache_detail::ArchiveReader;
using cache_detail::ArchiveWriter;
using cache_detail::fnv1a;

namespace {

constexpr char kMagic[8] = {'S', 'Y', 'M', 'C', 'P', 'R', 'E', 'P'};
#ifndef SYMCORR_VERSION_STRING
#define SYMCORR_VERSION_STRING "unknown"
#endif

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
  w.vec(s.limb_bend);
  w.vec(s.side_relation);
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
  s.limb_bend = r.vec<double>();
  s.side_relation = r.vec<signed char>();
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
  if (!s.limb_bend.empty() && s.limb_bend.size() != nf) fail("limb bends");
  if (!s.side_relation.empty() && s.side_relation.size() != nf * nf) fail("side relations");
  if (s.ic && s.ic->size() != static_cast<int>(nf)) fail("fuzzy-geodesic table");
  if (s.embedding.positions.rows() != static_cast<Eigen::Index>(nn)) fail("embedding");
}

}  // namespace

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

}  // namespace symcorr
