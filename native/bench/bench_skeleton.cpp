// symcorr_bench: per-mesh timings of the foundation stages on ../shared/data.
//
// usage: symcorr_bench [--data DIR] [--filter SUBSTRING] [--decimation [--repeat N]]
// Each mesh runs in a forked child so its peak memory (ru_maxrss) is its own.
// Prints one Markdown table row per mesh: faces, proxy kind, time of each stage, peak MB.
// --decimation: instead, times `decimate_tracked` against the OpenMesh DecimaterT
// reference (`decimate_tracked_reference`) on the proxy that extract_skeleton would
// decimate (the mesh without degenerate faces, holes filled when it is open), to
// 3000 vertices; best of N runs (default 3), wall and CPU time, and whether the
// outputs are identical.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "symcorr/geodesics/heat_method.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/core/validate_mesh.h"
#include "symcorr/skeleton/decimate_tracked.h"
#include "symcorr/skeleton/extract_skeleton.h"
#include "symcorr/skeleton/fill_holes.h"

using namespace symcorr;
namespace fs = std::filesystem;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Runs in the child: returns the table cells after "peak MB".
std::string measure(const std::string& path) {
  std::ostringstream row;
  StageTimings t;
  ScopedStageTimer tr(t, "read");
  const TriangleMesh mesh = read_mesh(path);
  tr.stop();
  const SkeletonResult res = extract_skeleton(mesh);
  const double skel_ms = res.timings.total();
  auto t0 = std::chrono::steady_clock::now();
  const HeatMethodSolver heat(mesh);
  const double factor_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  heat.distance(0);
  const double solve_ms = ms_since(t0);
  int ends = 0;
  for (NodeKind k : res.skeleton.kind) ends += k == NodeKind::End;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%d | %s | %d | %d | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | **%.0f** | %.0f | %.1f",
                mesh.n_faces(), res.components.empty() ? "-" : res.components[0].proxy.c_str(),
                res.skeleton.n_nodes(), ends, t.get("read"), res.timings.get("validate"), res.timings.get("proxy"),
                res.timings.get("decimate"), res.timings.get("contract"),
                res.timings.get("map_vertices") + res.timings.get("cleanup") + res.timings.get("join") +
                    res.timings.get("refine_map"),
                skel_ms,
                factor_ms, solve_ms);
  return buf;
}

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * ts.tv_sec + 1e-6 * ts.tv_nsec;
}

// The proxy extract_skeleton decimates for a one-component mesh: non-degenerate
// faces only (compact vertices), holes filled when the mesh is open.
TriangleMesh decimation_input(const TriangleMesh& mesh, std::string& kind) {
  const MeshReport rep = validate_mesh(mesh);
  const double eps = kDegenerateAreaTolerance * rep.bbox_diagonal * rep.bbox_diagonal;
  std::vector<int> id(mesh.n_vertices(), -1), keep;
  for (int f = 0; f < mesh.n_faces(); ++f)
    if (!is_degenerate_face(mesh, f, eps)) keep.push_back(f);
  TriangleMesh sub;
  sub.F.resize(static_cast<Eigen::Index>(keep.size()), 3);
  int nv = 0;
  for (size_t i = 0; i < keep.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      int& v = id[mesh.F(keep[i], k)];
      if (v < 0) v = nv++;
      sub.F(static_cast<Eigen::Index>(i), k) = v;
    }
  sub.V.resize(nv, 3);
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (id[v] >= 0) sub.V.row(id[v]) = mesh.V.row(v);
  sub.face_polygon.resize(keep.size());
  for (size_t i = 0; i < keep.size(); ++i) sub.face_polygon[i] = static_cast<int>(i);
  kind = "direct";
  if (validate_mesh(sub).is_closed()) return sub;
  const HoleFillResult filled = fill_holes(sub, 400);
  kind = filled.ok ? "holes-filled" : "open";
  return filled.ok ? filled.mesh : sub;
}

std::string measure_decimation(const std::string& path, int repeat) {
  const TriangleMesh mesh = read_mesh(path);
  std::string kind;
  const TriangleMesh proxy = decimation_input(mesh, kind);
  double ref_wall = 1e300, ref_cpu = 1e300, new_wall = 1e300, new_cpu = 1e300;
  bool identical = true;
  for (int r = 0; r < repeat; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = cpu_ms();
    const DecimatedMesh ref = decimate_tracked_reference(proxy, 3000);
    ref_cpu = std::min(ref_cpu, cpu_ms() - c0);
    ref_wall = std::min(ref_wall, ms_since(t0));
    t0 = std::chrono::steady_clock::now();
    c0 = cpu_ms();
    const DecimatedMesh fast = decimate_tracked(proxy, 3000);
    new_cpu = std::min(new_cpu, cpu_ms() - c0);
    new_wall = std::min(new_wall, ms_since(t0));
    identical = identical && ref.mesh.V == fast.mesh.V && ref.mesh.F == fast.mesh.F && ref.vertex_map == fast.vertex_map;
  }
  char buf[512];
  std::snprintf(buf, sizeof buf, "%d | %s | %d | %.0f | %.0f | %.0f | %.0f | %.1f× | %s", mesh.n_faces(), kind.c_str(),
                proxy.n_vertices(), ref_wall, ref_cpu, new_wall, new_cpu, ref_cpu / std::max(new_cpu, 1e-3),
                identical ? "yes" : "**NO**");
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data", filter;
  bool decimation = false;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
    else if (!std::strcmp(argv[i], "--filter") && i + 1 < argc) filter = argv[++i];
    else if (!std::strcmp(argv[i], "--decimation")) decimation = true;
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--help")) {
      std::cout << "usage: symcorr_bench [--data DIR] [--filter SUBSTRING] [--decimation [--repeat N]]\n"
                   "  default: per-stage skeleton timings, heat method, peak memory (Markdown table)\n"
                   "  --decimation: decimate_tracked vs the OpenMesh DecimaterT reference, best of N runs\n";
      return 0;
    } else {
      std::cerr << "unknown argument " << argv[i] << "\n";
      return 1;
    }
  }
  std::vector<std::string> meshes;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(data, ec))
    if (e.path().extension() == ".off" && e.path().string().find(filter) != std::string::npos)
      meshes.push_back(e.path().string());
  if (meshes.empty()) {
    std::cerr << "no .off meshes under " << data << "\n";
    return 1;
  }
  std::sort(meshes.begin(), meshes.end());
  if (decimation)
    std::cout << "| mesh | faces | proxy | proxy vertices | DecimaterT ms | DecimaterT CPU ms | decimate_tracked ms | "
                 "decimate_tracked CPU ms | speed-up (CPU) | identical | peak MB |\n"
              << "|---|---:|---|---:|---:|---:|---:|---:|---:|---|---:|\n";
  else
    std::cout << "| mesh | faces | proxy | nodes | ends | read ms | validate | proxy | decimate | contract | "
                 "map+clean+join+refine | **skeleton ms** | heat factor ms | heat solve ms | peak MB |\n"
              << "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  int failures = 0;
  for (const std::string& path : meshes) {
    int fd[2];
    if (pipe(fd) != 0) return 1;
    const pid_t pid = fork();
    if (pid == 0) {
      close(fd[0]);
      std::string line;
      try {
        line = decimation ? measure_decimation(path, repeat) : measure(path);
      } catch (const std::exception& e) {
        line = std::string("ERROR: ") + e.what();
      }
      if (write(fd[1], line.data(), line.size()) < 0) _exit(2);
      close(fd[1]);
      _exit(0);
    }
    close(fd[1]);
    std::string out;
    char buf[1024];
    ssize_t n;
    while ((n = read(fd[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<size_t>(n));
    close(fd[0]);
    int status = 0;
    struct rusage ru {};
    wait4(pid, &status, 0, &ru);
    const std::string name = fs::relative(path, data).string();
    if (!WIFEXITED(status) || out.rfind("ERROR", 0) == 0 || out.empty()) {
      ++failures;
      std::cout << "| " << name << " | " << (out.empty() ? "crashed" : out) << " |\n";
      continue;
    }
    std::cout << "| " << name << " | " << out << " | " << ru.ru_maxrss / 1024 << " |" << std::endl;
  }
  return failures == 0 ? 0 : 3;
}
