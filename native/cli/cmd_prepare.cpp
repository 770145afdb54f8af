// `symcorr prepare MESH... --cache DIR`: prepare shapes once and store them for later matches.
#include <chrono>
#include <iomanip>
#include <iostream>

#include "cli_common.h"

namespace symcorr::cli {
namespace {

const char* kHelp =
    "usage: symcorr prepare MESH... --cache DIR [options]\n"
    "\n"
    "Prepare each mesh for matching (skeleton, symmetry, structure, fuzzy geodesics, canonical\n"
    "forms) and store the result in the cache directory DIR, keyed by the mesh's content and the\n"
    "preparation options. 'symcorr match --cache DIR' and 'symcorr batch --cache DIR' then read\n"
    "it instead of preparing again. Entries already present are checked and kept; an entry of\n"
    "another format, or a corrupted one, is reported and replaced.\n"
    "\n"
    "options:\n"
    "      --cache DIR              cache directory (required; created when missing)\n"
    "      --mode thesis|electors   method the shapes are prepared for (default thesis)\n"
    "      --no-symmetry            prepare without symmetry detection\n"
    "      --no-diagnosis           prepare without the structure diagnosis\n"
    "  -v, --verbose                progress on stderr\n"
    "  -h, --help                   this help\n"
    "\n"
    "A mesh that cannot be prepared is reported and the others are still prepared; the exit code\n"
    "is then that of the first failure.\n";

}  // namespace

int cmd_prepare(int argc, char** argv) {
  return run_guarded("prepare", [&]() -> int {
    Args args(argc, argv, 2, joined({"--cache"}, match_option_values()),
              joined({"-h", "--help", "-v", "--verbose"}, match_option_flags()));
    if (args.has("-h") || args.has("--help")) {
      std::cout << kHelp;
      return kOk;
    }
    if (args.positional().empty()) throw UsageError("expected at least one MESH");
    if (!args.has("--cache")) throw UsageError("--cache DIR is required");
    MatchOptions opt = parse_match_options(args);
    if (args.has("-v") || args.has("--verbose")) opt.prepare.progress = stderr_progress();
    validate_options(opt.prepare);
    const PreparedShapeCache cache(args.get("--cache"));
    int status = kOk;
    for (const std::string& path : args.positional()) {
      try {
        bool hit = false;
        const auto start = std::chrono::steady_clock::now();
        const PreparedShape s = prepare_file(path, opt.prepare, nullptr, &cache, &hit);
        std::cout << path << ": " << (hit ? "in the cache" : "prepared") << ", " << s.n_features()
                  << " feature nodes, " << std::fixed << std::setprecision(3)
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
      } catch (...) {
        const ErrorReport e = classify_exception(std::current_exception());
        std::cerr << "symcorr prepare: " << path << ": " << e.message << "\n";
        if (status == kOk) status = e.code;
      }
    }
    return status;
  });
}

}  // namespace symcorr::cli
