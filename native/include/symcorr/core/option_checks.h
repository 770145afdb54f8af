#pragma once
/// \file option_checks.h
/// \brief Range checks of numeric options, with one message for every front end.
/// \ingroup core
///
/// Every stage validates its options once, at its entry (`validate_options` next to each options
/// struct), so the CLI, the Python module and the add-on refuse a NaN, a negative count or an
/// absurd budget with the same message before any work is done.

#include <string>

namespace symcorr {

/// \throw InvalidInputError "option 'name' must be a number in [lo, hi], got value" unless
/// `value` is finite and lo ≤ value ≤ hi.
void check_option(const char* name, double value, double lo, double hi);

/// As `check_option`, with an open lower bound: lo < value ≤ hi.
void check_option_above(const char* name, double value, double lo, double hi);

}  // namespace symcorr
