// pbvr: error types thrown by the host API.
//
// Every host-side failure is reported by throwing a subclass of pbvr::Error.
// The library never calls exit() or abort(): it is meant to live inside a
// running solver, which decides what an error means for it.
#pragma once

#include <stdexcept>
#include <string>

namespace pbvr {

/// Base class of every error the library throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The mesh or a field is malformed (empty, index out of range, NaN/Inf).
/// The message names the first offending item.
class InvalidMeshError : public Error {
 public:
  using Error::Error;
};

/// A setting, camera or transfer function is out of its valid range.
class InvalidArgumentError : public Error {
 public:
  using Error::Error;
};

/// A file could not be opened, or its contents are not what its format says.
/// The message names the file and, where it applies, the line.
class FileError : public Error {
 public:
  using Error::Error;
};

/// A requested backend is not available (not compiled in, or no device).
class BackendUnavailableError : public Error {
 public:
  using Error::Error;
};

/// An allocation would not fit (the message gives the estimate and what is free),
/// or a host allocation failed: the API's entry points turn std::bad_alloc (and
/// the std::length_error of an impossible container size) into this error,
/// whose message names what was being allocated.
class OutOfMemoryError : public Error {
 public:
  using Error::Error;
};

/// A valid request this build of pbvr does not carry out (the message says
/// what and what to do instead).
class UnsupportedError : public Error {
 public:
  using Error::Error;
};

/// A CUDA runtime call failed; the message carries the call, file and line.
class CudaError : public Error {
 public:
  using Error::Error;
};

}  // namespace pbvr
