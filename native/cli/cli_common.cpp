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

int run_guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << "symcorr " << command << ": " << e.what() << " (see symcorr " << command << " --help)\n";
    return kUsage;
  } catch (const InvalidInputError& e) {
    std::cerr << "symcorr " << command << ": invalid input: " << e.what() << "\n";
    return kBadInput;
  } catch (const IOError& e) {
    std::cerr << "symcorr " << command << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const TopologyError& e) {
    std::cerr << "symcorr " << command << ": topology problem: " << e.what() << "\n";
    return kProcessing;
  } catch (const SolverError& e) {
    std::cerr << "symcorr " << command << ": solver failure: " << e.what() << "\n";
    return kProcessing;
  } catch (const std::bad_alloc&) {
    std::cerr << "symcorr " << command << ": out of memory\n";
    return kProcessing;
  } catch (const std::exception& e) {
    std::cerr << "symcorr " << command << ": internal error: " << e.what() << "\n";
    return kInternal;
  }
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
