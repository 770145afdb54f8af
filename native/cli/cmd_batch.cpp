// `symcorr batch`: many pairs in one run, through the prepared-shape cache, resumable.
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "symcorr/core/exceptions.h"
#include "symcorr/io/atomic_file.h"
#include "symcorr/io/match_json.h"
#include "symcorr/pipeline/dense_result.h"

namespace symcorr::cli {
namespace fs = std::filesystem;
namespace {

const char* kHelp =
    "usage: symcorr batch --cache DIR --out DIR (--pairs FILE | --one-vs-all SOURCE TARGET... |\n"
    "                                              --all-pairs MESH...) [options]\n"
    "\n"
    "Match many pairs in one run. Every shape is prepared once and kept in the cache directory\n"
    "(see symcorr prepare), so a second run over the same library only matches. Each pair's\n"
    "result goes to OUT/<source>--<target>.json (format symcorr.match/1) and a table of all pairs\n"
    "to OUT/summary.tsv (source, target, result, status, matches, seconds, error).\n"
    "\n"
    "The run is resumable: a pair whose result file is already there is not matched again\n"
    "(status 'done'). A pair that fails is logged with its error (status 'failed') and the batch\n"
    "goes on.\n"
    "\n"
    "pairs (one of):\n"
    "      --pairs FILE             one pair per line: SOURCE TARGET (whitespace-separated, '#' starts\n"
    "                               a comment; relative paths are relative to FILE's folder)\n"
    "      --one-vs-all             the first MESH against each of the others\n"
    "      --all-pairs              every pair of the MESHes (each unordered pair once, in list order)\n"
    "\n"
    "options:\n"
    "      --cache DIR              prepared-shape cache (required; created when missing)\n"
    "      --out DIR                result folder (required; created when missing)\n"
    "      --mode thesis|electors   method (default thesis)\n"
    "      --no-partial, --no-orientation, --no-symmetry, --no-diagnosis, --disable TEST[,TEST],\n"
    "      --max-tree-nodes N       as for symcorr match\n"
    "      --dense                  also write each pair's dense surface map (\"vertex_map\", as\n"
    "                               symcorr match --dense); each mesh's dense shape is made once\n"
    "                               while it stays among the last four used\n"
    "  -v, --verbose                progress of each preparation on stderr\n"
    "  -h, --help                   this help\n"
    "\n"
    "Exit code 0 when every pair has a result, 3 when any pair failed (see summary.tsv).\n";

struct PairJob {
  std::string source, target, result;
};

std::vector<std::pair<std::string, std::string>> read_pairs_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw IOError("cannot read pairs file '" + file + "'");
  const fs::path folder = fs::path(file).parent_path();
  auto resolve = [&](const std::string& p) {
    const fs::path path(p);
    return path.is_absolute() || folder.empty() ? p : (folder / path).string();
  };
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::string a, b;
    if (!(fields >> a)) continue;
    if (!(fields >> b))
      throw UsageError("pairs file '" + file + "', line " + std::to_string(number) + ": expected SOURCE TARGET");
    pairs.emplace_back(resolve(a), resolve(b));
  }
  if (pairs.empty()) throw UsageError("pairs file '" + file + "' lists no pair");
  return pairs;
}

// OUT/<source stem>--<target stem>.json; pairs whose stems collide get a hash of their paths.
std::vector<PairJob> name_results(const std::vector<std::pair<std::string, std::string>>& pairs, const fs::path& out) {
  std::map<std::string, int> count;
  auto base = [](const std::pair<std::string, std::string>& p) {
    return fs::path(p.first).stem().string() + "--" + fs::path(p.second).stem().string();
  };
  for (const auto& p : pairs) ++count[base(p)];
  std::vector<PairJob> jobs;
  std::set<std::string> seen;
  for (const auto& p : pairs) {
    std::string name = base(p);
    if (count[name] > 1) {
      std::ostringstream h;
      h << std::hex << std::hash<std::string>{}(fs::absolute(p.first).string() + "\n" + fs::absolute(p.second).string());
      name += "-" + h.str().substr(0, 8);
    }
    if (!seen.insert(name).second) continue;  // the same pair listed twice: matched once
    jobs.push_back({p.first, p.second, (out / (name + ".json")).string()});
  }
  return jobs;
}

// A result written by an earlier run: atomic writes leave either nothing or a whole file, but a
// user may have edited or truncated it, so it must parse as a match result.
bool has_result(const std::string& file, int* matches) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  try {
    std::ifstream in(file);
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.contains("matches") || !j["matches"].is_array()) return false;
    *matches = static_cast<int>(j["matches"].size());
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::string tsv_field(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

int cmd_batch(int argc, char** argv) {
  return run_guarded("batch", [&]() -> int {
    Args args(argc, argv, 2, joined({"--cache", "--out", "--pairs"}, match_option_values()),
              joined({"-h", "--help", "-v", "--verbose", "--one-vs-all", "--all-pairs", "--dense"},
                     match_option_flags()));
    if (args.has("-h") || args.has("--help")) {
      std::cout << kHelp;
      return kOk;
    }
    if (!args.has("--cache")) throw UsageError("--cache DIR is required");
    if (!args.has("--out")) throw UsageError("--out DIR is required");
    const int sources = args.has("--pairs") + args.has("--one-vs-all") + args.has("--all-pairs");
    if (sources != 1) throw UsageError("give exactly one of --pairs FILE, --one-vs-all, --all-pairs");
    const auto& meshes = args.positional();
    std::vector<std::pair<std::string, std::string>> pairs;
    if (args.has("--pairs")) {
      if (!meshes.empty()) throw UsageError("--pairs FILE takes no MESH arguments");
      pairs = read_pairs_file(args.get("--pairs"));
    } else if (args.has("--one-vs-all")) {
      if (meshes.size() < 2) throw UsageError("--one-vs-all expects SOURCE and at least one TARGET");
      for (size_t i = 1; i < meshes.size(); ++i) pairs.emplace_back(meshes[0], meshes[i]);
    } else {
      if (meshes.size() < 2) throw UsageError("--all-pairs expects at least two meshes");
      for (size_t i = 0; i < meshes.size(); ++i)
        for (size_t j = i + 1; j < meshes.size(); ++j) pairs.emplace_back(meshes[i], meshes[j]);
    }
    std::string mode_name;
    MatchOptions opt = parse_match_options(args, &mode_name);
    if (args.has("-v") || args.has("--verbose")) opt.prepare.progress = stderr_progress();
    validate_options(opt);
    const PreparedShapeCache cache(args.get("--cache"));
    const fs::path out = args.get("--out");
    std::error_code ec;
    fs::create_directories(out, ec);
    if (!fs::is_directory(out, ec)) throw IOError("cannot create result folder '" + out.string() + "'");
    const std::string summary_file = (out / "summary.tsv").string();
    check_output_path(summary_file);
    const std::vector<PairJob> jobs = name_results(pairs, out);

    // The last few prepared shapes stay in memory (a one-vs-all source is read once).
    std::deque<std::pair<std::string, std::shared_ptr<const PreparedShape>>> recent;
    auto shape = [&](const std::string& path) -> std::shared_ptr<const PreparedShape> {
      for (const auto& [p, s] : recent)
        if (p == path) return s;
      auto s = std::make_shared<const PreparedShape>(prepare_file(path, opt.prepare, nullptr, &cache));
      recent.emplace_back(path, s);
      if (recent.size() > 4) recent.pop_front();
      return s;
    };

    const bool dense = args.has("--dense");
    std::deque<std::pair<std::string, std::shared_ptr<const DenseShape>>> recent_dense;
    auto dense_shape = [&](const std::string& path, const PreparedShape& S) -> std::shared_ptr<const DenseShape> {
      for (const auto& [p, d] : recent_dense)
        if (p == path) return d;
      auto d = std::make_shared<const DenseShape>(prepare_dense_shape(S.mesh));
      recent_dense.emplace_back(path, d);
      if (recent_dense.size() > 4) recent_dense.pop_front();
      return d;
    };

    std::ostringstream summary;
    summary << "source\ttarget\tresult\tstatus\tmatches\tseconds\terror\n";
    auto write_summary = [&]() {
      AtomicFileWriter w(summary_file);
      w.stream() << summary.str();
      w.commit();
    };
    int failed = 0, done = 0, matched = 0;
    for (size_t k = 0; k < jobs.size(); ++k) {
      const PairJob& job = jobs[k];
      const auto start = std::chrono::steady_clock::now();
      std::string status = "ok", error;
      int n_matches = 0;
      if (has_result(job.result, &n_matches)) {
        status = "done";
        ++done;
      } else {
        try {
          const auto P = shape(job.source);
          const auto Q = shape(job.target);
          MatchResult r = match_prepared(*P, *Q, opt);
          std::unique_ptr<DenseMap> map;
          std::string unavailable;
          if (dense) {
            if (match_landmarks(*P, *Q, r).size() < 3) {
              unavailable = "no dense map: it needs at least three matched features with distinct surface vertices";
            } else {
              map = std::make_unique<DenseMap>(dense_map_of_match(*P, *dense_shape(job.source, *P), *Q,
                                                                  *dense_shape(job.target, *Q), r));
              r.timings.merge(map->timings, "dense_");
            }
          }
          write_match_json(job.result,
                           match_to_json(*P, *Q, r, job.source, job.target, mode_name, 1, map.get(), unavailable));
          n_matches = static_cast<int>(r.matches.size());
          ++matched;
        } catch (...) {
          status = "failed";
          error = classify_exception(std::current_exception()).message;
          ++failed;
        }
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::ostringstream secs;
      secs << std::fixed << std::setprecision(3) << seconds;
      summary << tsv_field(job.source) << '\t' << tsv_field(job.target) << '\t' << tsv_field(job.result) << '\t'
              << status << '\t' << (status == "failed" ? "" : std::to_string(n_matches)) << '\t' << secs.str()
              << '\t' << tsv_field(error) << '\n';
      write_summary();
      std::cout << "[" << k + 1 << "/" << jobs.size() << "] " << job.source << " -> " << job.target << ": "
                << (status == "failed" ? "FAILED: " + error
                                       : std::to_string(n_matches) + " matches" + (status == "done" ? " (done earlier)" : ""))
                << ", " << secs.str() << " s" << std::endl;
    }
    std::cout << jobs.size() << " pairs: " << matched << " matched, " << done << " done earlier, " << failed
              << " failed -> " << summary_file << "\n";
    return failed ? kProcessing : kOk;
  });
}

}  // namespace symcorr::cli
