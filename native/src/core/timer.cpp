#include "symcorr/core/timer.h"

namespace symcorr {

void StageTimings::add(const std::string& name, double ms) {
  for (auto& e : entries)
    if (e.first == name) {
      e.second += ms;
      return;
    }
  entries.emplace_back(name, ms);
}

double StageTimings::get(const std::string& name) const {
  for (const auto& e : entries)
    if (e.first == name) return e.second;
  return 0.0;
}

double StageTimings::total() const {
  double t = 0;
  for (const auto& e : entries) t += e.second;
  return t;
}

void StageTimings::merge(const StageTimings& other, const std::string& prefix) {
  for (const auto& e : other.entries) add(prefix + e.first, e.second);
}

void ScopedStageTimer::stop() {
  if (stopped_) return;
  stopped_ = true;
  const auto now = std::chrono::steady_clock::now();
  timings_->add(name_, std::chrono::duration<double, std::milli>(now - start_).count());
}

}  // namespace symcorr
