#pragma once
/// \file timer.h
/// \brief Stage timing: every stage records its wall time in a `StageTimings`.

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace symcorr {

/// Ordered list of (stage name, milliseconds). Stages keep the order in which they ran.
struct StageTimings {
  std::vector<std::pair<std::string, double>> entries;  ///< (stage, ms)

  /// Add `ms` to stage `name` (created at the end if new).
  void add(const std::string& name, double ms);
  /// Milliseconds of `name`, 0 when absent.
  double get(const std::string& name) const;
  /// Sum of all stages.
  double total() const;
  /// Append all entries of `other`, each name prefixed by `prefix`.
  void merge(const StageTimings& other, const std::string& prefix = "");
};

/// Measures from construction; `stop()` adds the elapsed time to the timings once.
class ScopedStageTimer {
 public:
  ScopedStageTimer(StageTimings& timings, std::string name)
      : timings_(&timings), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedStageTimer() { stop(); }
  ScopedStageTimer(const ScopedStageTimer&) = delete;
  ScopedStageTimer& operator=(const ScopedStageTimer&) = delete;
  /// Record now (idempotent).
  void stop();

 private:
  StageTimings* timings_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
  bool stopped_ = false;
};

}  // namespace symcorr
