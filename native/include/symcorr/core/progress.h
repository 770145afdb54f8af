#pragma once
/// \file progress.h
/// \brief Progress reporting for long stages.
///
/// A `ProgressCallback` receives a stage name and a fraction in [0, 1]. It may
/// be empty. The CLI prints it with `--verbose`; the Python binding forwards it
/// to a Python callable; the Blender add-on drives the status-bar progress.

#include <functional>
#include <string>

namespace symcorr {

using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

/// Calls `cb` when it is set.
inline void report_progress(const ProgressCallback& cb, const std::string& stage, double fraction) {
  if (cb) cb(stage, fraction);
}

}  // namespace symcorr
