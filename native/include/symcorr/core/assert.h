#pragma once
/// \file assert.h
/// \brief `SYMCORR_ASSERT(cond, msg)`: an always-on internal check that throws
/// `symcorr::Error` with file and line instead of aborting the process (a
/// crash inside Blender would lose the artist's work).

#include <sstream>

#include "symcorr/core/exceptions.h"

#define SYMCORR_ASSERT(cond, msg)                                              \
  do {                                                                         \
    if (!(cond)) {                                                             \
      std::ostringstream symcorr_assert_os_;                                   \
      symcorr_assert_os_ << "internal error: " << msg << " (" #cond ") at "    \
                         << __FILE__ << ":" << __LINE__;                       \
      throw ::symcorr::Error(symcorr_assert_os_.str());                        \
    }                                                                          \
  } while (0)
