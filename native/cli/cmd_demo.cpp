// `symcorr demo`: extract and report the skeletons of two generated shapes.
#include <filesystem>
#include <iostream>

#include "cli_common.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/io/skeleton_json.h"
#include "symcorr/shapes/procedural.h"
#include "symcorr/skeleton/extract_skeleton.h"

namespace symcorr::cli {

int cmd_demo(int argc, char** argv) {
  return run_guarded("demo", [&]() -> int {
    Args args(argc, argv, 2, {"--out"}, {"-h", "--help", "-v", "--verbose"});
    if (args.has("-h") || args.has("--help")) {
      std::cout << "usage: symcorr demo [--out DIR] [-v]\n\n"
                   "Generate a quadruped and a humanoid (closed meshes built from a signed distance\n"
                   "field), extract their skeletons and write, for each NAME, DIR/NAME.obj (mesh),\n"
                   "DIR/NAME.skeleton.json and DIR/NAME.skeleton.obj (default DIR: demo_out).\n";
      return kOk;
    }
    const bool verbose = args.has("-v") || args.has("--verbose");
    const std::filesystem::path dir = args.get("--out", "demo_out");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw IOError("cannot create '" + dir.string() + "': " + ec.message());
    const std::pair<std::string, TriangleMesh> shapes[] = {{"quadruped", make_quadruped()},
                                                           {"humanoid", make_humanoid()}};
    for (const auto& [name, mesh] : shapes) {
      const std::string mesh_path = (dir / (name + ".obj")).string();
      write_mesh(mesh_path, mesh);
      const SkeletonResult res = extract_skeleton(mesh);
      SkeletonFileInfo info{mesh_path, res.timings};
      write_skeleton_json((dir / (name + ".skeleton.json")).string(), res.skeleton, info);
      write_skeleton_obj((dir / (name + ".skeleton.obj")).string(), res.skeleton);
      int ends = 0, junctions = 0;
      for (NodeKind k : res.skeleton.kind) {
        ends += k == NodeKind::End;
        junctions += k == NodeKind::Junction;
      }
      std::cout << name << ": " << mesh.n_faces() << " faces -> " << res.skeleton.n_nodes() << " nodes, " << ends
                << " ends, " << junctions << " junctions, " << skeleton_cycle_count(res.skeleton) << " loops in "
                << static_cast<int>(res.timings.total()) << " ms  (" << mesh_path << ")\n";
      if (verbose) std::cerr << format_timings(res.timings);
    }
    std::cout << "open the .obj files in any mesh viewer (or Blender) to inspect them\n";
    return kOk;
  });
}

}  // namespace symcorr::cli
