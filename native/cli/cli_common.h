#pragma once
// Shared helpers of the `symcorr` command-line tool: argument parsing,
// exit codes, verbose logging.
#include <exception>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "symcorr/core/timer.h"
#include "symcorr/cache/prepared_shape_cache.h"
#include "symcorr/pipeline/match.h"

namespace symcorr::cli {

/// Exit codes (documented in docs/cli.md).
enum ExitCode {
  kOk = 0,             ///< success
  kUsage = 1,          ///< bad command line
  kBadInput = 2,       ///< input file missing, unreadable or invalid
  kProcessing = 3,     ///< a stage failed on valid input (topology, solver)
  kInternal = 4        ///< unexpected internal error
};

/// Thrown for command-line mistakes; printed with the command's usage hint.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Minimal parser: positional arguments plus `--flag`, `--key value`, `-k value`.
class Args {
 public:
  /// `with_value` lists options that take a value (long and short spellings).
  Args(int argc, char** argv, int first, const std::vector<std::string>& with_value,
       const std::vector<std::string>& flags);
  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  double get_double(const std::string& name, double fallback) const;
  int get_int(const std::string& name, int fallback) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
};

/// Prints "[symcorr] message" to stderr when verbose.
void log(bool verbose, const std::string& message);

/// Formats stage timings as an aligned table.
std::string format_timings(const StageTimings& t);

/// Progress printer for --verbose: "[symcorr] <stage> <n>%" on stderr, at 0 %, every further 10 % of a
/// stage and at 100 % (the extraction reports many finer steps).
std::function<void(const std::string&, double)> stderr_progress();

/// Exit code and one-line message of an exception (the mapping `run_guarded` prints).
struct ErrorReport {
  int code = kInternal;
  std::string message;
};
ErrorReport classify_exception(std::exception_ptr error);

/// Options shared by `match`, `prepare` and `batch`: `--mode`, `--disable`, `--max-tree-nodes`
/// (with a value) and the `--no-*` switches.
const std::vector<std::string>& match_option_values();
const std::vector<std::string>& match_option_flags();
/// The match options those arguments select. \throw UsageError for a bad value.
MatchOptions parse_match_options(const Args& args, std::string* mode_name = nullptr);
/// `a` followed by `b`.
std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b);

/// \brief Read the mesh `path` and prepare it, through `cache` when it is not null (a note on
/// stderr when an existing entry was not usable). `from_cache` (optional) says whether the entry
/// was read. \throw what reading and preparing throw.
PreparedShape prepare_file(const std::string& path, const PrepareOptions& options, const Skeleton* skeleton,
                           const PreparedShapeCache* cache, bool* from_cache = nullptr);

/// Runs `body`, mapping symcorr exceptions to exit codes and one-line messages.
int run_guarded(const std::string& command, const std::function<int()>& body);

int cmd_skeleton(int argc, char** argv);
int cmd_info(int argc, char** argv);
int cmd_demo(int argc, char** argv);
int cmd_prepare(int argc, char** argv);
int cmd_batch(int argc, char** argv);
int cmd_match(int argc, char** argv);

}  // namespace symcorr::cli
