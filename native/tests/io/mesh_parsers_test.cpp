// The strict mesh parsers: every class of bad file gets its own true message, counts are checked
// before allocation, coordinates keep double precision.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "helpers.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/io/atomic_file.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/shapes/primitives.h"

using namespace symcorr;
using symcorr::test::temp_path;
using symcorr::test::write_temp;

namespace {

const char* kTetOff = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// The message of the InvalidInputError that parsing `text` as `format` throws ("" if none).
std::string parse_error(const std::string& text, const std::string& format) {
  try {
    parse_mesh(text, format);
  } catch (const InvalidInputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("other exception: ") + e.what();
  }
  return "";
}

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (int f = 0; f < m.n_faces(); ++f)
    v += m.V.row(m.F(f, 0)).dot(m.V.row(m.F(f, 1)).cross(m.V.row(m.F(f, 2)))) / 6.0;
  return v;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

template <class T>
void put(std::string& b, T v, bool big_endian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  if (big_endian)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  b.append(raw, sizeof(T));
}

// A binary PLY of the tetrahedron.
std::string binary_ply(bool big_endian) {
  std::string b = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment test\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                  "property uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const double V[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& v : V) {
    for (double c : v) put(b, c, big_endian);
    put<uint8_t>(b, 7);
  }
  const int F[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& f : F) {
    put<uint8_t>(b, 3);
    for (int i : f) put<int32_t>(b, i, big_endian);
  }
  return b;
}

// A binary STL of the tetrahedron.
std::string binary_stl() {
  std::string b(80, ' ');
  put<uint32_t>(b, 4);
  const float V[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int F[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& f : F) {
    for (int k = 0; k < 3; ++k) put<float>(b, 0.0f);
    for (int i : f)
      for (float c : V[i]) put<float>(b, c);
    put<uint16_t>(b, 0);
  }
  return b;
}

}  // namespace

TEST(MeshParsersTest, every_format_reads_the_tetrahedron) {
  const std::string obj = "# comment\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1/1/1 3//1 2\nf -4 -3 -1\nf 1 4 3\nf 2 3 4\n";
  const std::string stl =
      "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid t\n";
  const std::pair<std::string, std::string> files[] = {{kTetOff, "off"},          {obj, "obj"},
                                                       {binary_ply(false), "ply"}, {binary_ply(true), "ply"},
                                                       {binary_stl(), "stl"},      {stl, "stl"}};
  for (const auto& [data, format] : files) {
    const TriangleMesh m = parse_mesh(data, format);
    EXPECT_EQ(m.n_vertices(), 4) << format;
    EXPECT_EQ(m.n_faces(), 4) << format;
    EXPECT_NEAR(signed_volume(m), 1.0 / 6.0, 1e-12) << format;  // outward, as written
  }
}

TEST(MeshParsersTest, coordinates_are_read_as_doubles) {
  // 0.281526 as float is 0.28152599930763245; a translation by 1e9 must keep the shape.
  const std::string off = "OFF\n4 4 0\n1000000000.281526 0 0\n1000000001 0 0\n1000000000 1 0\n1000000000 0 1\n"
                          "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const TriangleMesh m = parse_mesh(off, "off");
  EXPECT_EQ(m.V(0, 0), 1000000000.281526);
  EXPECT_EQ(parse_mesh("OFF\n4 4 0\n0.281526 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "off").V(0, 0),
            0.281526);
}

TEST(MeshParsersTest, comments_before_the_off_keyword_and_counts_on_its_line) {
  EXPECT_EQ(parse_mesh(std::string("# made by hand\n\n") + kTetOff, "off").n_faces(), 4);
  EXPECT_EQ(parse_mesh("OFF 4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "off").n_faces(), 4);
  EXPECT_EQ(parse_mesh("COFF\n4 4 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n0 0 1 1 1 1 1\n"
                       "3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "off")
                .n_faces(),
            4);
}

TEST(MeshParsersTest, truncated_off_files_are_errors_that_name_the_line) {
  const std::string full = kTetOff;
  // Cut after the third face row, in the middle of the last one, and in the vertex rows.
  const std::string cut_rows = full.substr(0, full.find("3 1 2 3"));
  // Rows longer than the shortest possible ones, so that the size check before allocation lets
  // the cut through and the row parser has to find it.
  const std::string wide = "OFF\n4 4 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n0.0 0.0 1.0\n"
                           "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string cut_face = wide.substr(0, wide.size() - 3);
  const std::string cut_vertex = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1";
  EXPECT_TRUE(contains(parse_error(cut_rows, "off"), "truncated")) << parse_error(cut_rows, "off");
  const std::string e = parse_error(cut_face, "off");
  EXPECT_TRUE(contains(e, "line 10") && contains(e, "vertex 2 of face 3")) << e;
  EXPECT_EQ(parse_error(cut_face, "off"), e);  // the same message every time
  EXPECT_FALSE(parse_error(cut_vertex, "off").empty());
  // More vertices claimed than present: the face rows cannot all be read.
  EXPECT_FALSE(parse_error("OFF\n6 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "off").empty());
}

TEST(MeshParsersTest, header_counts_are_checked_against_the_file_size_before_allocation) {
  // Two billion vertices claimed by a file of a few bytes: refused at once, nothing allocated.
  const std::string e = parse_error("OFF\n2000000000 2000000000 0\n0 0 0\n", "off");
  EXPECT_TRUE(contains(e, "the file is truncated or its header is wrong")) << e;
  EXPECT_TRUE(contains(parse_error("OFF\n-5 4 0\n0 0 0\n", "off"), "out of range"));
  EXPECT_TRUE(contains(parse_error("OFF\n99999999999999999999 4 0\n", "off"), "out of range"));
  const std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n";
  EXPECT_TRUE(contains(parse_error(ply, "ply"), "truncated or its header is wrong")) << parse_error(ply, "ply");
}

TEST(MeshParsersTest, each_number_problem_has_its_own_message) {
  const auto off = [](const std::string& x) {
    return "OFF\n4 4 0\n" + x + " 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  };
  EXPECT_TRUE(contains(parse_error(off("1e999"), "off"), "overflows a double")) << parse_error(off("1e999"), "off");
  EXPECT_TRUE(contains(parse_error(off("nan"), "off"), "non-finite")) << parse_error(off("nan"), "off");
  EXPECT_TRUE(contains(parse_error(off("1,5"), "off"), "expected a number")) << parse_error(off("1,5"), "off");
  EXPECT_EQ(parse_mesh(off("1e-999"), "off").V(0, 0), 0.0);  // underflow is zero, not an error
  EXPECT_TRUE(contains(parse_error("OFF\n0 0 0\n", "off"), "0 vertices")) << parse_error("OFF\n0 0 0\n", "off");
  EXPECT_TRUE(contains(parse_error("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 9\n", "off"), "refers to vertex 9"));
  EXPECT_TRUE(contains(parse_error("v 0 0 0\nv 1 0 0\nf 1 2 0\n", "obj"), "index 0"));
  EXPECT_TRUE(contains(parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "obj"), "refers to vertex 7"));
  EXPECT_TRUE(contains(parse_error("OFF BINARY\n4 4 0\n", "off"), "binary OFF"));
}

TEST(MeshParsersTest, truncated_binary_files_are_errors) {
  const std::string ply = binary_ply(false);
  const std::string e = parse_error(ply.substr(0, ply.size() - 10), "ply");
  EXPECT_TRUE(contains(e, "truncated")) << e;
  const std::string stl = binary_stl();
  const std::string s = parse_error(stl.substr(0, stl.size() - 20), "stl");
  EXPECT_TRUE(contains(s, "declares 4 triangles")) << s;
  EXPECT_TRUE(contains(parse_error(stl.substr(0, 40), "stl"), "fewer than the 84"));
  // ASCII STL cut between facets: no endsolid.
  const std::string ascii = "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\n"
                            "endloop\nendfacet\n";
  EXPECT_TRUE(contains(parse_error(ascii, "stl"), "no 'endsolid'")) << parse_error(ascii, "stl");
}

TEST(MeshParsersTest, a_nan_in_a_binary_stl_is_rejected_not_merged) {
  std::string stl = binary_stl();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&stl[84 + 50 * 2 + 12 + 4], &nan, 4);  // y of the first corner of triangle 2
  EXPECT_TRUE(contains(parse_error(stl, "stl"), "triangle 2")) << parse_error(stl, "stl");
}

TEST(MeshParsersTest, garbage_never_crashes) {
  // Every prefix of every format's file, and bytes flipped at every position: an error or a mesh.
  const std::pair<std::string, std::string> files[] = {{kTetOff, "off"}, {binary_ply(false), "ply"}, {binary_stl(), "stl"}};
  int errors = 0;
  for (const auto& [data, format] : files)
    for (size_t n = 0; n < data.size(); ++n) {
      std::string prefix = data.substr(0, n), flipped = data;
      flipped[n] = static_cast<char>(flipped[n] ^ 0x5a);
      for (const std::string& d : {prefix, flipped}) {
        try {
          parse_mesh(d, format);
        } catch (const Error&) {
          ++errors;
        }
      }
    }
  EXPECT_GT(errors, 0);
}

TEST(MeshFilesTest, a_folder_is_reported_as_a_folder) {
  const std::string dir = temp_path("a_folder.off");
  std::filesystem::create_directories(dir);
  try {
    read_mesh(dir);
    FAIL();
  } catch (const IOError& e) {
    EXPECT_TRUE(contains(e.what(), "is a directory")) << e.what();
  }
}

TEST(AtomicFileTest, a_failed_write_leaves_the_earlier_file_as_it_was) {
  const std::string path = temp_path("atomic_keep.off");
  write_mesh(path, make_icosphere(1, 1.0));
  std::ifstream before_is(path);
  const std::string before((std::istreambuf_iterator<char>(before_is)), std::istreambuf_iterator<char>());
  // A child process with a 4 KB file-size limit writes a large mesh over it: the write fails.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    rlimit lim{4096, 4096};
    setrlimit(RLIMIT_FSIZE, &lim);
    try {
      write_mesh(path, make_icosphere(4, 1.0));
    } catch (const IOError&) {
      _exit(3);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  std::ifstream after_is(path);
  const std::string after((std::istreambuf_iterator<char>(after_is)), std::istreambuf_iterator<char>());
  EXPECT_EQ(after, before);
  EXPECT_EQ(read_mesh(path).n_vertices(), make_icosphere(1, 1.0).n_vertices());
  // No temporary file is left behind.
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    EXPECT_EQ(entry.path().string().find("atomic_keep.off.part-"), std::string::npos) << entry.path();
}

TEST(AtomicFileTest, a_missing_folder_is_an_error_before_anything_is_written) {
  EXPECT_THROW(check_output_path("/nonexistent_symcorr_dir/out.json"), IOError);
  EXPECT_THROW(write_mesh("/nonexistent_symcorr_dir/out.off", make_icosphere(1, 1.0)), IOError);
  EXPECT_NO_THROW(check_output_path(temp_path("fine.json")));
  EXPECT_THROW(check_output_path(std::filesystem::path(temp_path("x")).parent_path().string()), IOError);
}
