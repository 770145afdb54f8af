#include "cli_common.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "symcorr/core/exceptions.h"
#include "symcorr/io/read_mesh.h"

namespace symcorr::cli {

Args::Args(int argc, char** argv, int first, const std::vector<std::string>& with_value,
           const std::vector<std::string>& flags) {
  auto in = [](const std::vector<std::string>& l, const std::string& s) {
    for (const auto& x : l)
      if (x == s) return true;
    return false;
  };
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && std::isdigit(static_cast<unsigned char>(a[1])))) {
      std::string value;
      const auto eq = a.find('=');
      bool inline_value = false;
      if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
        value = a.substr(eq + 1);
        a = a.substr(0, eq);
        inline_value = true;
      }
      if (in(with_value, a)) {
        if (!inline_value) {
          if (i + 1 >= argc) throw UsageError("option " + a + " needs a value");
          value = argv[++i];
        }
        values_[a] = value;
      } else if (in(flags, a)) {
        values_[a] = "1";
      } else {
        throw UsageError("unknown option " + a);
      }
    } else {
      positional_.push_back(a);
    }
  }
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double Args::get_double(const std::string& name, double fallback) const {
  if (!has(name)) return fallback;
  try {
    size_t pos = 0;
    const double v = std::stod(get(name), &pos);
    if (pos != get(name).size()) throw std::invalid_argument("trailing");
    return v;
  } catch (const std::exception&) {
    throw UsageError("option " + name + " expects a number, got '" + get(name) + "'");
  }
}

int Args::get_int(const std::string& name, int fallback) const {
  if (!has(name)) return fallback;
  try {
    size_t pos = 0;
    const int v = std::stoi(get(name), &pos);
    if (pos != get(name).size()) throw std::invalid_argument("trailing");
    return v;
  } catch (const std::exception&) {
    throw UsageError("option " + name + " expects an integer, got '" + get(name) + "'");
  }
}

void log(bool verbose, const std::string& message) {
  if (verbose) std::cerr << "[symcorr] " << message << std::endl;
}

std::string format_timings(const StageTimings& t) {
  std::ostringstream os;
  for (const auto& e : t.entries)
    os << "  " << std::left << std::setw(16) << e.first << std::right << std::setw(10) << std::fixed
       << std::setprecision(1) << e.second << " ms\n";
  os << "  " << std::left << std::setw(16) << "total" << std::right << std::setw(10) << std::fixed
     << std::setprecision(1) << t.total() << " ms\n";
  return os.str();
}

ErrorReport classify_exception(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const UsageError& e) {
    return {kUsage, e.what()};
  } catch (const InvalidInputError& e) {
    return {kBadInput, std::string("invalid input: ") + e.what()};
  } catch (const IOError& e) {
    return {kBadInput, e.what()};
  } catch (const TopologyError& e) {
    return {kProcessing, std::string("topology problem: ") + e.what()};
  } catch (const SolverError& e) {
    return {kProcessing, std::string("solver failure: ") + e.what()};
  } catch (const std::bad_alloc&) {
    return {kProcessing, "out of memory"};
  } catch (const std::exception& e) {
    return {kInternal, std::string("internal error: ") + e.what()};
  } catch (...) {
    return {kInternal, "internal error"};
  }
}

int run_guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (...) {
    const ErrorReport r = classify_exception(std::current_exception());
    std::cerr << "symcorr " << command << ": " << r.message;
    if (r.code == kUsage) std::cerr << " (see symcorr " << command << " --help)";
    std::cerr << "\n";
    return r.code;
  }
}

PreparedShape prepare_file(const std::string& path, const PrepareOptions& options, const Skeleton* skeleton,
                           const PreparedShapeCache* cache, bool* from_cache) {
  if (cache) {
    std::string note;
    PreparedShape s = cache->prepare_file(path, options, skeleton, path, from_cache, &note);
    if (!note.empty()) std::cerr << "[symcorr] " << note << "\n";
    return s;
  }
  StageTimings read_t;
  ScopedStageTimer t_read(read_t, "read");
  const TriangleMesh mesh = read_mesh(path);
  t_read.stop();
  if (from_cache) *from_cache = false;
  PreparedShape s = prepare_shape(mesh, options, skeleton, path);
  read_t.merge(s.timings);
  s.timings = read_t;
  return s;
}

const std::vector<std::string>& match_option_values() {
  static const std::vector<std::string> v = {"--mode", "--disable", "--max-tree-nodes"};
  return v;
}

const std::vector<std::string>& match_option_flags() {
  static const std::vector<std::string> v = {"--no-partial", "--no-orientation", "--no-symmetry", "--no-diagnosis"};
  return v;
}

MatchOptions parse_match_options(const Args& args, std::string* mode_name_out) {
  const std::string mode_name = args.get("--mode", "thesis");
  MatchMode mode;
  if (mode_name == "thesis") mode = MatchMode::Thesis;
  else if (mode_name == "electors") mode = MatchMode::Electors;
  else throw UsageError("--mode must be thesis or electors");
  if (mode_name_out) *mode_name_out = mode_name;
  MatchOptions opt = MatchOptions::for_mode(mode);
  opt.search.partial = !args.has("--no-partial");
  if (args.has("--no-orientation")) opt.search.enabled[static_cast<int>(PruneTest::Orientation)] = false;
  if (args.has("--no-symmetry")) opt.prepare.use_symmetry = false;
  if (args.has("--no-diagnosis")) opt.prepare.use_diagnosis = false;
  opt.search.max_tree_nodes = args.get_int("--max-tree-nodes", static_cast<int>(opt.search.max_tree_nodes));
  if (opt.search.max_tree_nodes <= 0) throw UsageError("--max-tree-nodes must be > 0");
  if (args.has("--disable")) {
    std::string list = args.get("--disable") + ",";
    for (size_t pos = 0, next; (next = list.find(',', pos)) != std::string::npos; pos = next + 1) {
      const std::string name = list.substr(pos, next - pos);
      if (name.empty()) continue;
      bool found = false;
      for (int t = 0; t < kPruneTestCount; ++t)
        if (name == prune_test_name(static_cast<PruneTest>(t))) {
          opt.search.enabled[t] = false;
          found = true;
        }
      if (!found) throw UsageError("unknown test '" + name + "' in --disable");
    }
  }
  return opt;
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::function<void(const std::string&, double)> stderr_progress() {
  auto last = std::make_shared<std::map<std::string, int>>();
  return [last](const std::string& stage, double f) {
    const int step = static_cast<int>(std::floor(10.0 * std::clamp(f, 0.0, 1.0)));
    auto it = last->find(stage);
    if (it != last->end() && step <= it->second) return;
    (*last)[stage] = step;
    std::cerr << "[symcorr] " << stage << " " << 10 * step << "%" << std::endl;
  };
}

}  // namespace symcorr::cli
