// `symcorr match SOURCE TARGET`: feature-node correspondence between two meshes.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "symcorr/io/atomic_file.h"
#include "symcorr/io/match_json.h"
#include "symcorr/io/read_mesh.h"
#include "symcorr/io/skeleton_json.h"
#include "symcorr/pipeline/dense_result.h"
#include "symcorr/pipeline/match.h"

namespace symcorr::cli {
namespace {

const char* kHelp =
    "usage: symcorr match SOURCE TARGET [options]\n"
    "\n"
    "Find a (possibly partial) correspondence between the skeleton feature nodes of two\n"
    "meshes and write it as JSON (format symcorr.match/1, docs/match_format.md).\n"
    "\n"
    "options:\n"
    "  -o, --output FILE            result JSON (default: match.json)\n"
    "      --source-skeleton FILE   use this skeleton JSON for SOURCE instead of extracting one\n"
    "      --target-skeleton FILE   same for TARGET\n"
    "      --cache DIR              read prepared shapes from DIR and store new ones there\n"
    "                               (see symcorr prepare; created when missing)\n"
    "      --mode thesis|electors   method (default thesis; electors = Au et al. 2010 baseline)\n"
    "      --no-partial             every feature must be matched\n"
    "      --no-orientation         disable the left/right orientation test\n"
    "      --no-symmetry            disable symmetry detection (and its tests)\n"
    "      --no-diagnosis           disable the structure diagnosis\n"
    "      --disable TEST[,TEST]    switch off pruning tests: kind centricity trunk_distance path_length\n"
    "                               path_radius topology symmetry spatial orientation bound icd_bound\n"
    "      --max-tree-nodes N       search node budget (default 300000)\n"
    "      --dense                  also write the dense surface map: \"vertex_map\", one target point\n"
    "                               [face, b0, b1, b2] per source vertex (docs/match_format.md)\n"
    "      --explain                per-stage counts and timings on stdout\n"
    "      --check-pairs S:T[,S:T]  walk the search tree along this correspondence (feature ids) and\n"
    "                               print, in search order, the first pruning test rejecting each pair\n"
    "  -v, --verbose                progress on stderr\n"
    "  -h, --help                   this help\n";

}  // namespace

int cmd_match(int argc, char** argv) {
  return run_guarded("match", [&]() -> int {
    Args args(argc, argv, 2,
              joined({"-o", "--output", "--source-skeleton", "--target-skeleton", "--check-pairs", "--cache"},
                     match_option_values()),
              joined({"-h", "--help", "--explain", "--dense", "-v", "--verbose"}, match_option_flags()));
    if (args.has("-h") || args.has("--help")) {
      std::cout << kHelp;
      return kOk;
    }
    if (args.positional().size() != 2) throw UsageError("expected SOURCE and TARGET meshes");
    std::string mode_name;
    MatchOptions opt = parse_match_options(args, &mode_name);
    const bool verbose = args.has("-v") || args.has("--verbose");
    if (verbose)
      opt.prepare.progress = opt.progress = stderr_progress();
    // Arguments and output paths are checked before any work (a bad one must not cost a match).
    std::vector<std::pair<int, int>> check_pairs;
    if (args.has("--check-pairs")) {
      std::string list = args.get("--check-pairs") + ",";
      for (size_t pos = 0, next; (next = list.find(',', pos)) != std::string::npos; pos = next + 1) {
        const std::string item = list.substr(pos, next - pos);
        if (item.empty()) continue;
        const size_t colon = item.find(':');
        if (colon == std::string::npos) throw UsageError("--check-pairs expects S:T items, got '" + item + "'");
        try {
          check_pairs.push_back({std::stoi(item.substr(0, colon)), std::stoi(item.substr(colon + 1))});
        } catch (const std::exception&) {
          throw UsageError("--check-pairs: '" + item + "' is not S:T with integer feature ids");
        }
      }
      if (check_pairs.empty()) throw UsageError("--check-pairs: no S:T pair given");
    }
    const std::string out = args.get("--output", args.get("-o", "match.json"));
    check_output_path(out);
    const std::string src = args.positional()[0], tgt = args.positional()[1];
    std::unique_ptr<PreparedShapeCache> cache;
    if (args.has("--cache")) cache = std::make_unique<PreparedShapeCache>(args.get("--cache"));
    Skeleton sa, sb;
    const bool has_sa = args.has("--source-skeleton"), has_sb = args.has("--target-skeleton");
    if (has_sa) sa = read_skeleton_json(args.get("--source-skeleton"));
    if (has_sb) sb = read_skeleton_json(args.get("--target-skeleton"));
    validate_options(opt);  // before two preparations, not after them
    StageTimings all;
    ScopedStageTimer t_src(all, "prepare_source");
    const PreparedShape P = prepare_file(src, opt.prepare, has_sa ? &sa : nullptr, cache.get());
    t_src.stop();
    ScopedStageTimer t_tgt(all, "prepare_target");
    const PreparedShape Q = prepare_file(tgt, opt.prepare, has_sb ? &sb : nullptr, cache.get());
    t_tgt.stop();
    MatchResult r = match_prepared(P, Q, opt);
    all.merge(r.timings);
    r.timings = all;
    std::unique_ptr<DenseMap> dense;
    std::string dense_unavailable;
    if (args.has("--dense")) {
      if (match_landmarks(P, Q, r).size() < 3) {
        dense_unavailable = "no dense map: it needs at least three matched features with distinct surface vertices";
      } else {
        if (verbose) std::cerr << "[symcorr] dense map...\n";
        dense = std::make_unique<DenseMap>(dense_map_of_match(P, Q, r));
        r.timings.merge(dense->timings, "dense_");
      }
    }
    write_match_json(out, match_to_json(P, Q, r, src, tgt, mode_name, 1, dense.get(), dense_unavailable));
    std::cout << src << " -> " << tgt << ": " << r.matches.size() << " matches (" << mode_name << ") -> " << out
              << (r.reason.empty() ? "" : "  [" + r.reason + "]") << "\n";
    if (args.has("--explain")) {
      for (const auto* S : {&P, &Q}) {
        std::cout << (S == &P ? "source" : "target") << ": " << S->n_features() << " feature nodes, "
                  << S->symmetry.axes.size() << " symmetry axes, " << S->symmetry.pairs.size() << " symmetry pairs, "
                  << S->symmetry.groups.size() << " groups, " << S->structure.core_nodes.size() << " core nodes, "
                  << S->structure.weak_connecters.size() << " weak connecters, " << S->structure.n_parts
                  << " sub-skeletons\n";
        for (const auto& m : S->messages) std::cout << "  note: " << m << "\n";
      }
      std::cout << "search: " << r.search.visited << " tree nodes visited, " << r.search.leaves << " leaves, "
                << r.candidates << " candidates, " << r.electors << " electors, best path " << r.search.best_matches
                << " matches" << (r.search.work_budget_hit ? " (work budget hit)" : r.search.budget_hit ? " (node budget hit)" : "") << "\n  pruned:";
      for (int t = 0; t < kPruneTestCount; ++t)
        std::cout << " " << prune_test_name(static_cast<PruneTest>(t)) << "=" << r.search.pruned[t];
      std::cout << "\nSA iteration: " << r.sa.initial_paths << " initial paths, " << r.sa.iterations << " rounds, "
                << r.sa.accepted << " accepted, ICD "
                << r.sa.icd << "\n";
      for (const auto& m : r.messages) std::cout << "note: " << m << "\n";
      std::cout << "timings:\n" << format_timings(r.timings);
    }
    if (!check_pairs.empty()) {
      const auto& pairs = check_pairs;
      SearchOptions so = opt.search;
      so.mode = opt.mode;
      const auto verdicts = explain_correspondence(P, Q, pairs, so);
      std::cout << "check-pairs (search order):\n";
      for (const auto& v : verdicts)
        std::cout << "  level " << v.level << ": " << v.source << " -> " << v.target << "  "
                  << (v.failed_test < 0 ? "passes" : std::string("rejected by ") +
                                                         prune_test_name(static_cast<PruneTest>(v.failed_test)))
                  << "  (centricity " << P.centricity[v.source] << " / " << Q.centricity[v.target] << ", trunk "
                  << P.trunk[v.source] << " / " << Q.trunk[v.target] << ", part share " << P.part_share[v.source]
                  << " / " << Q.part_share[v.target] << ")\n";
      if (pairs.size() >= 2) std::cout << "  ICD " << icd_normalized(*P.ic, *Q.ic, pairs) << "\n";
    }
    return kOk;
  });
}

}  // namespace symcorr::cli
