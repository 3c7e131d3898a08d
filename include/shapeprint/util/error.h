// Errors that carry the offending file and a one-line description.
#pragma once

#include <stdexcept>
#include <string>

namespace shapeprint {

/// Thrown for bad input: the message is "<file>: <problem>", fit for a one-line CLI error.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& problem);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// Thrown when two fingerprints (or a fingerprint and a parameter set) cannot be compared.
class IncompatibleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shapeprint
