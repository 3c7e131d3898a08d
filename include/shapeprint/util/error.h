// The library's errors: each carries a kind, so that front ends map it to an exit code or an
// exception class without reading the message, and a one-line message fit for a CLI error.
#pragma once

#include <stdexcept>
#include <string>

namespace shapeprint {

/// What went wrong, as a front end tells it apart. std::invalid_argument from the library means
/// ErrorKind::Parameter too.
enum class ErrorKind {
  MissingFile,     ///< the named file does not exist
  UnreadableFile,  ///< it exists but cannot be opened or read
  MalformedInput,  ///< it was read but is not what it should be (or a shape with no usable surface)
  Parameter,       ///< a parameter outside its domain
  Resource,        ///< the estimated work or memory exceeds the limits
  Incompatible,    ///< fingerprints (or a fingerprint and parameters) that cannot be compared
  Store,           ///< the shape database: cannot be opened, locked, not a store, a name clash
};

/// "missing file", "malformed input", ...: for messages and documentation.
const char* to_string(ErrorKind kind);

/// The base of the library's own errors.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

/// Bad input: the message is "<file>: <problem>".
class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& problem,
             ErrorKind kind = ErrorKind::MalformedInput);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// Thrown when two fingerprints (or a fingerprint and a parameter set) cannot be compared.
class IncompatibleError : public Error {
 public:
  explicit IncompatibleError(const std::string& message)
      : Error(ErrorKind::Incompatible, message) {}
};

}  // namespace shapeprint
