#include "shapeprint/util/error.h"

namespace shapeprint {

const char* to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::MissingFile:
      return "missing file";
    case ErrorKind::UnreadableFile:
      return "unreadable file";
    case ErrorKind::MalformedInput:
      return "malformed input";
    case ErrorKind::Parameter:
      return "parameter";
    case ErrorKind::Resource:
      return "resource";
    case ErrorKind::Incompatible:
      return "incompatible fingerprints";
    case ErrorKind::Store:
      return "store";
  }
  return "error";
}

InputError::InputError(const std::string& file, const std::string& problem, ErrorKind kind)
    : Error(kind, file + ": " + problem), file_(file) {}

}  // namespace shapeprint
