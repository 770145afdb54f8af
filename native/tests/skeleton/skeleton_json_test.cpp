#include "symcorr/io/skeleton_json.h"

#include <gtest/gtest.h>

#include "helpers.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/extract_skeleton.h"

using namespace symcorr;

namespace {

Skeleton y_skeleton() {
  Skeleton s;
  s.positions.resize(4, 3);
  s.positions << 0, 0, 0, 1, 0, 0, -1, 1, 0, -1, -1, 0;
  s.edges = {{0, 1}, {0, 2}, {0, 3}};
  s.radius = Eigen::Vector4d(0.5, 0.1, 0.2, 0.3);
  s.vertex_node = {0, 1, 2, 3, 3};
  normalize_skeleton(s);
  return s;
}

}  // namespace

TEST(SkeletonJsonTest, round_trip_keeps_everything) {
  const Skeleton s = extract_skeleton(make_limbed_body(4)).skeleton;
  const std::string path = symcorr::test::temp_path("body.skeleton.json");
  write_skeleton_json(path, s, {"body.obj", {}});
  SkeletonFileInfo info;
  const Skeleton r = read_skeleton_json(path, &info);
  EXPECT_EQ(info.mesh, "body.obj");
  ASSERT_EQ(r.n_nodes(), s.n_nodes());
  EXPECT_LT((r.positions - s.positions).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.radius - s.radius).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.edges, s.edges);
  EXPECT_EQ(r.kind, s.kind);
  EXPECT_EQ(r.vertex_node, s.vertex_node);
  EXPECT_EQ(skeleton_to_json(r), skeleton_to_json(s));
}

TEST(SkeletonJsonTest, fixed_fields_are_present) {
  const std::string text = skeleton_to_json(y_skeleton());
  for (const char* field : {"\"nodes\"", "\"edges\"", "\"vertex_node\"", "\"position\"", "\"radius\"", "\"kind\"",
                            "\"junction\"", "\"end\""})
    EXPECT_NE(text.find(field), std::string::npos) << field;
}

TEST(SkeletonJsonTest, edited_file_with_custom_ids_is_renumbered) {
  const std::string text = R"({"nodes": [{"id": 10, "position": [0,0,0], "radius": 1, "kind": "regular"},
                                         {"id": 20, "position": [1,0,0]},
                                         {"id": 30, "position": [2,0,0]}],
                               "edges": [[10, 20], [20, 30], [30, 20]],
                               "vertex_node": [10, 30]})";
  const Skeleton s = skeleton_from_json(text);
  EXPECT_EQ(s.n_nodes(), 3);
  EXPECT_EQ(s.n_edges(), 2);  // duplicate dropped
  EXPECT_EQ(s.kind[0], NodeKind::End);  // kinds recomputed from edges
  EXPECT_EQ(s.kind[1], NodeKind::Regular);
  EXPECT_EQ(s.vertex_node, (std::vector<int>{0, 2}));
}

TEST(SkeletonJsonTest, malformed_content_gives_specific_errors) {
  auto message = [](const std::string& text) {
    try {
      skeleton_from_json(text);
    } catch (const InvalidInputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message("[]").find("object"), std::string::npos);
  EXPECT_NE(message(R"({"edges": []})").find("nodes"), std::string::npos);
  EXPECT_NE(message(R"({"nodes": [{"position": [0,0]}], "edges": []})").find("position"), std::string::npos);
  EXPECT_NE(message(R"({"nodes": [{"position": [0,0,0]}], "edges": [[0, 5]]})").find("unknown node"), std::string::npos);
  EXPECT_NE(message(R"({"nodes": [{"position": [0,0,0], "kind": "elbow"}], "edges": []})").find("kind"), std::string::npos);
  EXPECT_NE(message(R"({"nodes": [{"id": 1, "position": [0,0,0]}, {"id": 1, "position": [1,0,0]}], "edges": []})")
                .find("duplicated"),
            std::string::npos);
  // A number beyond double range makes the JSON library throw its own exception type: reported as
  // invalid input like every other problem (found by fuzz_skeleton_json).
  EXPECT_NE(message(R"({"nodes": [{"position": [1e999,0,0]}], "edges": []})").find("not valid JSON"),
            std::string::npos);
  EXPECT_NE(message(R"({"nodes": [{"position": [0,0,0], "id": 99999999999999999999}], "edges": []})"),
            "no error");
  EXPECT_THROW(read_skeleton_json("/nonexistent/skeleton.json"), IOError);
}

TEST(SkeletonModelTest, kinds_loops_and_remap) {
  Skeleton s = y_skeleton();
  EXPECT_EQ(s.kind[0], NodeKind::Junction);
  EXPECT_EQ(s.kind[1], NodeKind::End);
  EXPECT_EQ(skeleton_cycle_count(s), 0);
  s.edges.push_back({1, 2});
  normalize_skeleton(s);
  EXPECT_EQ(skeleton_cycle_count(s), 1);
  // Remap a tiny "mesh" of points near each node.
  TriangleMesh m;
  m.V.resize(4, 3);
  m.V << 0.1, 0, 0, 1.1, 0, 0, -1.1, 1.1, 0, -1.1, -1.1, 0;
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  remap_skeleton_to_mesh(s, m);
  EXPECT_EQ(s.vertex_node, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_NEAR(s.radius[1], 0.1, 1e-12);
}
