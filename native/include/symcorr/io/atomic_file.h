#pragma once
/// \file atomic_file.h
/// \brief Output files that appear whole or not at all.
/// \ingroup io
///
/// A batch that fails half-way (disk full, a file-size limit, a crash) must never leave a
/// truncated result, nor clobber a valid earlier one. `AtomicFileWriter` writes to a temporary
/// file in the destination's folder and renames it over the destination only once everything
/// has been written and flushed (a rename within one file system is atomic on POSIX).

#include <fstream>
#include <string>

namespace symcorr {

/// \brief Check, before any work is done, that `path` can be written: its folder exists and is
/// writable and `path` is not a folder. \throw IOError naming the problem.
void check_output_path(const std::string& path);

/// \brief Writes `path` through a temporary file `path.part-<pid>` in the same folder.
///
/// Write to `stream()`, then call `commit()`. Without a successful `commit()` (an exception, an
/// early return) the temporary file is removed and `path` is left as it was.
class AtomicFileWriter {
 public:
  /// \throw IOError when the folder is missing or not writable.
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ostream& stream() { return os_; }
  /// Flush, check that every write succeeded and move the file into place.
  /// \throw IOError when a write failed (disk full, file-size limit) or the rename failed.
  void commit();

 private:
  std::string path_, temp_;
  std::ofstream os_;
  bool committed_ = false;
};

}  // namespace symcorr
