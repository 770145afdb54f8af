// libFuzzer target for the skeleton JSON reader: any input ends in a skeleton or a symcorr::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "symcorr/core/exceptions.h"
#include "symcorr/io/skeleton_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    symcorr::skeleton_from_json(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const symcorr::Error&) {
  }
  return 0;
}
