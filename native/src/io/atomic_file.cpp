#include "symcorr/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "symcorr/core/exceptions.h"

namespace symcorr {
namespace fs = std::filesystem;

void check_output_path(const std::string& path) {
  if (path.empty()) throw IOError("empty output path");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw IOError("cannot write '" + path + "': it is a directory");
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  if (!fs::is_directory(folder, ec))
    throw IOError("cannot write '" + path + "': folder '" + folder.string() + "' does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw IOError("cannot write '" + path + "': folder '" + folder.string() + "' is not writable");
  if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
    throw IOError("cannot write '" + path + "': the file exists and is not writable");
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  check_output_path(path_);
  // Unique per process and per writer: threads of one process (a Dask worker) may write the same
  // path at once, and each must rename its own complete file.
  static std::atomic<long long> counter{0};
  temp_ = path_ + ".part-" + std::to_string(static_cast<long long>(::getpid())) + "-" + std::to_string(counter++);
  os_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!os_) throw IOError("cannot write '" + path_ + "': cannot create '" + temp_ + "' (" + std::strerror(errno) + ")");
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_) return;
  os_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void AtomicFileWriter::commit() {
  os_.flush();
  const bool ok = static_cast<bool>(os_);
  os_.close();
  if (!ok || os_.fail()) {
    std::error_code ec;
    fs::remove(temp_, ec);
    throw IOError("cannot write '" + path_ + "': writing failed (disk full or file-size limit?); '" + path_ +
                  "' was left as it was");
  }
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) {
    fs::remove(temp_, ec);
    throw IOError("cannot write '" + path_ + "': " + ec.message());
  }
  committed_ = true;
}

}  // namespace symcorr
