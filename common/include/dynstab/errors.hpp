// Typed errors of dynstab. Library code throws; only main() maps them to exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace dynstab {

/// Base of every error dynstab raises on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// Process exit code main() returns for this error.
  virtual int exit_code() const { return 1; }
};

/// A bad case file or command-line input: unknown key, wrong type, value out of range.
class InputError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 2; }
};

/// A computed result failed a check (surface not closed, negative cell volume, ...).
class CheckError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 3; }
};

/// A stage or option that is not built yet.
class NotImplementedError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 4; }
};

/// A file could not be read or written.
class IoError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 5; }
};

/// A run stopped on request (a signal) after saving what lets the same command continue.
class StoppedError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 6; }
};

}  // namespace dynstab
