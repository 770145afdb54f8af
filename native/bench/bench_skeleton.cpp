// symcorr_bench: per-mesh timings of the foundation stages on ../shared/data.
//
// usage: symcorr_bench [--data DIR] [--filter SUBSTRING]   (prints a Markdown table)
// Each mesh runs in a forked child so its peak memory (ru_maxrss) is its own.
// Prints one table row per mesh: faces, proxy kind, time of each stage, peak MB.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "symcorr/geodesics/heat_method.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/skeleton/extract_skeleton.h"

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

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data", filter;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
    else if (!std::strcmp(argv[i], "--filter") && i + 1 < argc) filter = argv[++i];
    else if (!std::strcmp(argv[i], "--help")) {
      std::cout << "usage: symcorr_bench [--data DIR] [--filter SUBSTRING]\n";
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
        line = measure(path);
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
