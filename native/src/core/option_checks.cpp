#include "symcorr/core/option_checks.h"

#include <cmath>
#include <sstream>

#include "symcorr/core/exceptions.h"

namespace symcorr {
namespace {

std::string number(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

[[noreturn]] void refuse(const char* name, double value, const std::string& range) {
  throw InvalidInputError(std::string("option '") + name + "' must be a number in " + range + ", got " + number(value));
}

}  // namespace

void check_option(const char* name, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) refuse(name, value, "[" + number(lo) + ", " + number(hi) + "]");
}

void check_option_above(const char* name, double value, double lo, double hi) {
  if (!std::isfinite(value) || value <= lo || value > hi) refuse(name, value, "(" + number(lo) + ", " + number(hi) + "]");
}

}  // namespace symcorr
