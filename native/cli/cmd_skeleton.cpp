// `symcorr skeleton MESH`: curve-skeleton extraction.
#include <iomanip>
#include <iostream>

#include "cli_common.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/io/atomic_file.h"
#include "symcorr/io/skeleton_json.h"
#include "symcorr/skeleton/extract_skeleton.h"

namespace symcorr::cli {
namespace {

const char* kHelp =
    "usage: symcorr skeleton MESH [options]\n"
    "\n"
    "Extract the curve skeleton of MESH (.obj .off .ply .stl). Open, non-manifold and\n"
    "multi-component meshes are repaired on a closed proxy; every input vertex is mapped\n"
    "to a skeleton node (see docs/skeleton.md).\n"
    "\n"
    "options:\n"
    "  -o, --output FILE          skeleton JSON (default: MESH without extension + .skeleton.json)\n"
    "      --obj FILE             also write the skeleton as an OBJ polyline\n"
    "      --proxy auto|level-set proxy strategy (default auto)\n"
    "      --target-vertices N    decimate proxies to about N vertices, 0 = never (default 3000)\n"
    "      --spur-ratio R         remove end branches shorter than R x bbox diagonal (default 0.01)\n"
    "      --merge-ratio R        contract edges shorter than R x bbox diagonal (default 0.004)\n"
    "      --junction-merge F     contract junction-junction paths shorter than F x junction radius (default 1)\n"
    "      --spur-extent F        remove end branches reaching less than F x junction radius (default 1.2)\n"
    "      --no-medial            disable medial centring (faster, less centred)\n"
    "      --quality Q            CGAL quality_speed_tradeoff (default 0.1)\n"
    "      --max-iterations N     CGAL contraction iteration cap (default 500)\n"
    "  -v, --verbose              progress, per-stage timings and repair notes on stderr\n"
    "  -h, --help                 this help\n";

std::string default_output(const std::string& mesh) {
  const auto dot = mesh.find_last_of('.');
  const auto slash = mesh.find_last_of('/');
  const std::string stem = (dot == std::string::npos || (slash != std::string::npos && dot < slash)) ? mesh : mesh.substr(0, dot);
  return stem + ".skeleton.json";
}

}  // namespace

int cmd_skeleton(int argc, char** argv) {
  return run_guarded("skeleton", [&]() -> int {
    Args args(argc, argv, 2,
              {"-o", "--output", "--obj", "--proxy", "--target-vertices", "--spur-ratio", "--merge-ratio",
               "--quality", "--max-iterations", "--junction-merge", "--spur-extent"},
              {"-v", "--verbose", "-h", "--help", "--no-medial"});
    if (args.has("-h") || args.has("--help")) {
      std::cout << kHelp;
      return kOk;
    }
    if (args.positional().size() != 1) throw UsageError("expected exactly one MESH argument");
    const bool verbose = args.has("-v") || args.has("--verbose");
    const std::string mesh_path = args.positional()[0];
    const std::string out = args.get("--output", args.get("-o", default_output(mesh_path)));
    check_output_path(out);  // before the work, not after it
    if (args.has("--obj")) check_output_path(args.get("--obj"));

    SkeletonOptions opt;
    const std::string proxy = args.get("--proxy", "auto");
    if (proxy == "auto") opt.proxy_mode = ProxyMode::Auto;
    else if (proxy == "level-set") opt.proxy_mode = ProxyMode::LevelSet;
    else throw UsageError("--proxy must be auto or level-set");
    opt.proxy_target_vertices = args.get_int("--target-vertices", opt.proxy_target_vertices);
    opt.cleanup.spur_length_ratio = args.get_double("--spur-ratio", opt.cleanup.spur_length_ratio);
    opt.cleanup.merge_length_ratio = args.get_double("--merge-ratio", opt.cleanup.merge_length_ratio);
    opt.mcf.quality_speed_tradeoff = args.get_double("--quality", opt.mcf.quality_speed_tradeoff);
    opt.cleanup.junction_merge_factor = args.get_double("--junction-merge", opt.cleanup.junction_merge_factor);
    opt.cleanup.spur_radius_factor = args.get_double("--spur-extent", opt.cleanup.spur_radius_factor);
    opt.mcf.max_iterations = args.get_int("--max-iterations", opt.mcf.max_iterations);
    if (args.has("--no-medial")) opt.mcf.is_medially_centered = false;
    if (opt.proxy_target_vertices < 0) throw UsageError("--target-vertices must be >= 0");
    if (opt.mcf.max_iterations <= 0) throw UsageError("--max-iterations must be > 0");
    if (verbose)
      opt.progress = stderr_progress();

    StageTimings timings;
    ScopedStageTimer t_read(timings, "read");
    const TriangleMesh mesh = read_mesh(mesh_path);
    t_read.stop();
    log(verbose, "read " + mesh_path + ": " + std::to_string(mesh.n_vertices()) + " vertices, " +
                     std::to_string(mesh.n_faces()) + " triangles");
    const SkeletonResult res = extract_skeleton(mesh, opt);
    timings.merge(res.timings);
    log(verbose, "mesh: " + res.mesh_report.summary());
    for (const auto& m : res.messages) log(verbose, m);
    log(verbose, "clean-up: " + std::to_string(res.cleanup.merged_nodes) + " short edges contracted, " +
                     std::to_string(res.cleanup.removed_spurs) + " spurs (" + std::to_string(res.cleanup.removed_nodes) +
                     " nodes) removed, " + std::to_string(res.cleanup.merged_junctions) + " junction pair(s) merged");

    SkeletonFileInfo info;
    info.mesh = mesh_path;
    info.timings = timings;
    ScopedStageTimer t_write(timings, "write");
    write_skeleton_json(out, res.skeleton, info);
    if (args.has("--obj")) write_skeleton_obj(args.get("--obj"), res.skeleton);
    t_write.stop();

    int ends = 0, junctions = 0;
    for (NodeKind k : res.skeleton.kind) {
      ends += k == NodeKind::End;
      junctions += k == NodeKind::Junction;
    }
    std::cout << mesh_path << ": " << res.skeleton.n_nodes() << " nodes, " << res.skeleton.n_edges() << " edges, "
              << ends << " ends, " << junctions << " junctions, " << skeleton_cycle_count(res.skeleton)
              << " loops -> " << out << (args.has("--obj") ? " + " + args.get("--obj") : std::string()) << "\n";
    if (verbose) std::cerr << "[symcorr] timings:\n" << format_timings(timings);
    return kOk;
  });
}

}  // namespace symcorr::cli
