// `symcorr demo`: placeholder until procedural shapes land.
#include "cli_common.h"
namespace symcorr::cli {
int cmd_demo(int, char**) { return kOk; }
}  // namespace symcorr::cli
