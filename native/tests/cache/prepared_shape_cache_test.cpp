#include "symcorr/cache/prepared_shape_cache.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "prepared_shapes.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/io/match_json.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/pipeline/match.h"
#include "symcorr/shapes/procedural.h"

using namespace symcorr;
namespace fs = std::filesystem;

namespace {

const MatchOptions& thesis() {
  static const MatchOptions o = MatchOptions::for_mode(MatchMode::Thesis);
  return o;
}

const PreparedShape& quadruped() {
  static const PreparedShape q = prepare_shape(make_quadruped(), thesis().prepare, nullptr, "quadruped");
  return q;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("symcorr_cache_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

PreparedShape round_trip(const PreparedShape& s) {
  const std::string key = prepared_shape_key(s.mesh, thesis().prepare);
  CacheLookup back = deserialize_prepared_shape(serialize_prepared_shape(s, key), key);
  EXPECT_TRUE(back.shape.has_value()) << back.message;
  return back.shape ? *back.shape : PreparedShape{};
}

}  // namespace

TEST(PreparedShapeCacheTest, a_shape_read_back_matches_exactly_like_the_one_written) {
  const PreparedShape& P = test::prepared_humanoid();
  const PreparedShape& Q = quadruped();
  const PreparedShape P2 = round_trip(P), Q2 = round_trip(Q);
  ASSERT_EQ(P2.n_features(), P.n_features());
  EXPECT_EQ(P2.skeleton.n_nodes(), P.skeleton.n_nodes());
  EXPECT_EQ(P2.symmetry.pairs, P.symmetry.pairs);
  EXPECT_EQ(P2.structure.core_nodes, P.structure.core_nodes);
  EXPECT_EQ(P2.handedness, P.handedness);
  ASSERT_TRUE(P2.ic);
  EXPECT_EQ(P2.ic->table(), P.ic->table());
  // The whole match (every score, the ICD, the statistics) is the same bit for bit.
  for (const auto& [a, b, a2, b2] : {std::tuple{&P, &Q, &P2, &Q2}, std::tuple{&P, &P, &P2, &P2}}) {
    const MatchResult r = match_prepared(*a, *b, thesis()), r2 = match_prepared(*a2, *b2, thesis());
    ASSERT_EQ(r.matches.size(), r2.matches.size());
    for (size_t i = 0; i < r.matches.size(); ++i) {
      EXPECT_EQ(r.matches[i].source, r2.matches[i].source);
      EXPECT_EQ(r.matches[i].target, r2.matches[i].target);
      EXPECT_EQ(r.matches[i].score, r2.matches[i].score);
    }
    EXPECT_EQ(r.sa.icd, r2.sa.icd);
    EXPECT_EQ(r.search.visited, r2.search.visited);
  }
}

TEST(PreparedShapeCacheTest, the_key_follows_the_mesh_the_options_and_a_given_skeleton) {
  const PreparedShape& P = test::prepared_humanoid();
  const PrepareOptions& o = thesis().prepare;
  const std::string k = prepared_shape_key(P.mesh, o);
  EXPECT_EQ(k, prepared_shape_key(P.mesh, o));  // deterministic
  TriangleMesh moved = P.mesh;
  moved.V(3, 1) += 1e-9;
  EXPECT_NE(k, prepared_shape_key(moved, o));
  PrepareOptions other = o;
  other.symmetry.pair_threshold += 0.01;
  EXPECT_NE(k, prepared_shape_key(P.mesh, other));
  other = o;
  other.canonical_form.check_samples.pop_back();
  EXPECT_NE(k, prepared_shape_key(P.mesh, other));
  other = o;
  other.progress = [](const std::string&, double) {};  // progress reporting changes nothing
  EXPECT_EQ(k, prepared_shape_key(P.mesh, other));
  // Same mesh: same mesh part of the key; a given skeleton changes only the preparation part.
  const std::string ks = prepared_shape_key(P.mesh, o, &P.skeleton);
  EXPECT_EQ(k.substr(0, 16), ks.substr(0, 16));
  EXPECT_NE(k, ks);
  Skeleton edited = P.skeleton;
  edited.positions(0, 0) += 0.01;
  EXPECT_NE(ks, prepared_shape_key(P.mesh, o, &edited));
}

TEST(PreparedShapeCacheTest, bad_entries_are_reported_and_never_misread) {
  const PreparedShape& P = test::prepared_humanoid();
  const std::string key = prepared_shape_key(P.mesh, thesis().prepare);
  const std::string bytes = serialize_prepared_shape(P, key);
  // Another key (other options or another mesh under this name).
  CacheLookup foreign = deserialize_prepared_shape(bytes, key + "x");
  EXPECT_FALSE(foreign.shape);
  EXPECT_NE(foreign.message.find("another shape or other options"), std::string::npos) << foreign.message;
  // Another format version.
  std::string old = bytes;
  old[8] = static_cast<char>(old[8] + 1);
  CacheLookup other_version = deserialize_prepared_shape(old, key);
  EXPECT_FALSE(other_version.shape);
  EXPECT_NE(other_version.message.find("format"), std::string::npos) << other_version.message;
  // Not a cache file at all.
  EXPECT_FALSE(deserialize_prepared_shape("OFF\n3 1 0\n", key).shape);
  EXPECT_FALSE(deserialize_prepared_shape("", key).shape);
  // Every truncation and a flipped byte anywhere in the payload: refused, no crash.
  int refused = 0, tried = 0;
  for (size_t cut = 0; cut < bytes.size(); cut += 1 + bytes.size() / 97) {
    ++tried;
    refused += !deserialize_prepared_shape(bytes.substr(0, cut), key).shape;
  }
  for (size_t at = 60; at < bytes.size(); at += 1 + bytes.size() / 89) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    ++tried;
    const CacheLookup r = deserialize_prepared_shape(bad, key);
    refused += !r.shape;
    if (r.shape) ADD_FAILURE() << "flipped byte " << at << " was not detected";
  }
  EXPECT_EQ(refused, tried);
}

TEST(PreparedShapeCacheTest, the_directory_cache_prepares_once_and_replaces_a_corrupted_entry) {
  TempDir dir;
  const PreparedShapeCache cache(dir.path.string());
  const TriangleMesh mesh = make_quadruped();
  bool hit = true;
  std::string note;
  const PreparedShape first = cache.prepare(mesh, thesis().prepare, nullptr, "a", &hit, &note);
  EXPECT_FALSE(hit);
  EXPECT_TRUE(note.empty());
  const std::string file = cache.path_for(prepared_shape_key(mesh, thesis().prepare));
  ASSERT_TRUE(fs::exists(file));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1);  // no temporary file left behind
  const PreparedShape second = cache.prepare(mesh, thesis().prepare, nullptr, "b", &hit, &note);
  EXPECT_TRUE(hit);
  EXPECT_EQ(second.name, "b");
  EXPECT_GT(second.timings.get("cache_read"), 0.0);
  EXPECT_EQ(second.n_features(), first.n_features());
  // Corrupt the entry: it is reported, prepared again and replaced by a valid one.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(file) / 2));
    f.put('\x7f');
    f.put('\x00');
  }
  const PreparedShape third = cache.prepare(mesh, thesis().prepare, nullptr, "c", &hit, &note);
  EXPECT_FALSE(hit);
  EXPECT_NE(note.find("corrupted"), std::string::npos) << note;
  EXPECT_EQ(third.n_features(), first.n_features());
  EXPECT_TRUE(cache.read(prepared_shape_key(mesh, thesis().prepare)).shape.has_value());
}

TEST(PreparedShapeCacheTest, a_file_in_place_of_the_directory_is_a_clear_error) {
  TempDir dir;
  fs::create_directories(dir.path);
  const fs::path file = dir.path / "not_a_dir";
  std::ofstream(file) << "x";
  EXPECT_THROW({ const PreparedShapeCache cache(file.string()); }, IOError);
}

TEST(PreparedShapeCacheTest, a_file_seen_before_is_not_read_again_and_a_changed_file_is) {
  TempDir dir;
  const PreparedShapeCache cache((dir.path / "cache").string());
  const std::string file = (dir.path / "shape.off").string();
  TriangleMesh mesh = make_quadruped();
  write_mesh(file, mesh);
  bool hit = true;
  const PreparedShape a = cache.prepare_file(file, thesis().prepare, nullptr, "", &hit);
  EXPECT_FALSE(hit);
  EXPECT_EQ(a.name, file);
  EXPECT_GT(a.timings.get("read"), 0.0);
  const PreparedShape b = cache.prepare_file(file, thesis().prepare, nullptr, "b", &hit);
  EXPECT_TRUE(hit);
  EXPECT_EQ(b.timings.get("read"), 0.0);  // only the entry was read, not the mesh
  EXPECT_EQ(b.mesh.V, a.mesh.V);
  // Same size, other content, later modification time: read, hashed and prepared again.
  mesh.V(0, 2) = -mesh.V(0, 2);
  fs::last_write_time(file, fs::last_write_time(file) - std::chrono::seconds(5));
  const auto before = fs::last_write_time(file);
  write_mesh(file, mesh);
  ASSERT_NE(fs::last_write_time(file), before);
  const PreparedShape c = cache.prepare_file(file, thesis().prepare, nullptr, "", &hit);
  EXPECT_FALSE(hit);
  EXPECT_EQ(c.mesh.V(0, 2), mesh.V(0, 2));
  EXPECT_THROW(cache.prepare_file((dir.path / "missing.off").string(), thesis().prepare, nullptr), IOError);
}
