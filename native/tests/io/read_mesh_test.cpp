#include "symcorr/io/read_mesh.h"

#include <gtest/gtest.h>

#include <limits>

#include "helpers.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/core/validate_mesh.h"
#include "symcorr/shapes/primitives.h"

using namespace symcorr;
using symcorr::test::write_temp;

namespace {

// Round trip through every format keeps vertex order and faces.
class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, preserves_vertex_order_and_faces) {
  TriangleMesh m = make_icosphere(2, 1.5);
  // Shuffle the vertex order so identity order cannot pass by accident.
  const int n = m.n_vertices();
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = (i * 37 + 11) % n;  // 37 coprime with 162
  TriangleMesh s = m;
  for (int i = 0; i < n; ++i) s.V.row(perm[i]) = m.V.row(i);
  for (int f = 0; f < m.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) s.F(f, k) = perm[m.F(f, k)];
  const std::string path = symcorr::test::temp_path("roundtrip." + GetParam());
  write_mesh(path, s);
  const TriangleMesh r = read_mesh(path);
  ASSERT_EQ(r.n_vertices(), s.n_vertices());
  ASSERT_EQ(r.n_faces(), s.n_faces());
  if (GetParam() != "stl") {
    EXPECT_LT((r.V - s.V).cwiseAbs().maxCoeff(), 1e-6);  // OpenMesh parses single precision
    EXPECT_TRUE((r.F.array() == s.F.array()).all());
  } else {
    // STL has no shared vertices: vertices are numbered by first appearance.
    for (int f = 0; f < r.n_faces(); ++f)
      for (int k = 0; k < 3; ++k) EXPECT_LT((r.V.row(r.F(f, k)) - s.V.row(s.F(f, k))).norm(), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values("obj", "off", "ply", "stl"));

}  // namespace

TEST(ReadMeshTest, polygons_are_triangulated_and_remembered) {
  const std::string p = write_temp("quad.obj",
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                                   "f 1 2 3 4\nf 2 5 6 3\n");
  const TriangleMesh m = read_mesh(p);
  EXPECT_EQ(m.n_vertices(), 6);
  EXPECT_EQ(m.n_faces(), 4);
  EXPECT_EQ(m.face_polygon, (std::vector<int>{0, 0, 1, 1}));
  EXPECT_NEAR(surface_area(m), 2.0, 1e-12);
}

TEST(ReadMeshTest, nonmanifold_file_keeps_file_vertex_count) {
  // Three triangles share the edge (0, 1): a non-manifold "book". OpenMesh's own
  // importer would duplicate vertices; ours must not.
  const std::string p = write_temp("book.off",
                                   "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                                   "3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  const TriangleMesh m = read_mesh(p);
  EXPECT_EQ(m.n_vertices(), 5);
  ASSERT_EQ(m.n_faces(), 3);
  EXPECT_EQ(m.F(2, 2), 4);
  const MeshReport r = validate_mesh(m);
  EXPECT_EQ(r.n_nonmanifold_edges, 1);
}

TEST(ReadMeshTest, unused_vertices_keep_their_index) {
  const std::string p = write_temp("sparse.obj", "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 2 3 4\n");
  const TriangleMesh m = read_mesh(p);
  EXPECT_EQ(m.n_vertices(), 4);
  EXPECT_EQ(m.F(0, 0), 1);
  EXPECT_DOUBLE_EQ(m.V(0, 0), 9.0);
  EXPECT_EQ(validate_mesh(m).n_unreferenced_vertices, 1);
}

TEST(ReadMeshErrorsTest, missing_file_is_io_error) {
  EXPECT_THROW(read_mesh("/nonexistent/dir/mesh.off"), IOError);
}

TEST(ReadMeshErrorsTest, unknown_extension_is_io_error) {
  const std::string p = write_temp("mesh.xyz", "1 2 3\n");
  EXPECT_THROW(read_mesh(p), IOError);
}

TEST(ReadMeshErrorsTest, empty_file_is_invalid_input) {
  const std::string p = write_temp("empty.obj", "");
  EXPECT_THROW(read_mesh(p), InvalidInputError);
}

TEST(ReadMeshErrorsTest, points_without_faces_are_rejected) {
  const std::string p = write_temp("cloud.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  try {
    read_mesh(p);
    FAIL() << "expected InvalidInputError";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
  }
}

TEST(ReadMeshErrorsTest, nan_coordinate_is_rejected_with_its_line) {
  const std::pair<std::string, std::string> files[] = {
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"},
      {"nan.obj", "v 0 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n"},
      {"nan.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 NaN\n0 1 0\n3 0 1 2\n"}};
  for (const auto& [name, text] : files) {
    try {
      read_mesh(write_temp(name, text));
      FAIL() << name << ": expected InvalidInputError";
    } catch (const InvalidInputError& e) {
      EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << name << ": " << e.what();
    }
  }
}

TEST(ReadMeshErrorsTest, all_degenerate_faces_are_rejected) {
  const std::string p = write_temp("degen.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n");
  try {
    read_mesh(p);
    FAIL() << "expected InvalidInputError";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos) << e.what();
  }
}

TEST(ReadMeshErrorsTest, garbage_file_is_an_error_not_a_crash) {
  const std::string p = write_temp("garbage.ply", "this is not a ply file\n\x01\x02\x03");
  EXPECT_THROW(read_mesh(p), Error);
}

TEST(ValidateMeshTest, reports_each_problem_class) {
  TriangleMesh m;
  EXPECT_THROW(validate_mesh(m), InvalidInputError);  // no vertices
  m = make_icosphere(1);
  m.V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate_mesh(m), InvalidInputError);
  m = make_icosphere(1);
  m.F(5, 2) = m.n_vertices();
  EXPECT_THROW(validate_mesh(m), InvalidInputError);
  m = make_icosphere(1);
  m.V.setZero();
  EXPECT_THROW(validate_mesh(m), InvalidInputError);  // zero-size bounding box

  m = make_icosphere(2);
  MeshReport r = validate_mesh(m);
  EXPECT_TRUE(r.is_closed());
  EXPECT_EQ(r.n_components, 1);
  EXPECT_EQ(r.n_vertices - (r.n_faces * 3 / 2) + r.n_faces, 2);  // Euler characteristic
  // Open it: remove one face -> 3 boundary edges.
  TriangleMesh open = m;
  open.F = m.F.bottomRows(m.n_faces() - 1);
  r = validate_mesh(open);
  EXPECT_EQ(r.n_boundary_edges, 3);
  EXPECT_EQ(r.n_nonmanifold_edges, 0);
}
