// libFuzzer target for one of the project's mesh parsers (OFF, OBJ, PLY, STL), chosen at compile
// time by SYMCORR_FUZZ_FORMAT. Any input must end in a mesh or a symcorr::Error: a crash, a
// sanitizer report, a hang or an allocation beyond the fuzzer's limit is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "symcorr/core/exceptions.h"
#include "symcorr/io/read_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    symcorr::parse_mesh(std::string_view(reinterpret_cast<const char*>(data), size), SYMCORR_FUZZ_FORMAT);
  } catch (const symcorr::Error&) {
  }
  return 0;
}
