// `symcorr info MESH`: validation report.
#include <iostream>

#include "cli_common.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/core/validate_mesh.h"

namespace symcorr::cli {

int cmd_info(int argc, char** argv) {
  return run_guarded("info", [&]() -> int {
    Args args(argc, argv, 2, {}, {"-h", "--help"});
    if (args.has("-h") || args.has("--help")) {
      std::cout << "usage: symcorr info MESH\n\nRead and validate MESH; print counts of vertices, faces,\n"
                   "components, boundary / non-manifold edges and degenerate faces.\n";
      return kOk;
    }
    if (args.positional().size() != 1) throw UsageError("expected exactly one MESH argument");
    const TriangleMesh mesh = read_mesh(args.positional()[0]);
    const MeshReport r = validate_mesh(mesh);
    std::cout << args.positional()[0] << ": " << r.summary() << ", area " << r.area << ", bbox diagonal "
              << r.bbox_diagonal << "\n";
    return kOk;
  });
}

}  // namespace symcorr::cli
