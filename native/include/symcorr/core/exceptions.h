#pragma once
/// \file exceptions.h
/// \brief The exception types every symcorr entry point may throw.
///
/// All derive from `symcorr::Error`, itself a `std::runtime_error`, so callers
/// can catch one type. The Python binding maps them to `symcorr.Error`
/// subclasses (`InvalidInputError` is also a `ValueError`, `IOError` an `OSError`).

#include <stdexcept>
#include <string>

namespace symcorr {

/// Base of all symcorr errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input is unusable: no faces, non-finite coordinates, bad indices, ...
class InvalidInputError : public Error {
 public:
  using Error::Error;
};

/// A file could not be opened, parsed or written.
class IOError : public Error {
 public:
  using Error::Error;
};

/// The mesh topology does not allow the operation (and could not be repaired).
class TopologyError : public Error {
 public:
  using Error::Error;
};

/// A numerical solver failed (factorization, non-convergence).
class SolverError : public Error {
 public:
  using Error::Error;
};

}  // namespace symcorr
