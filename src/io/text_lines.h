// Line-by-line tokens of a text file, for shapeprint's own mesh and cloud readers: every error
// names the file and the line.
#pragma once

#include <charconv>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "shapeprint/util/error.h"

namespace shapeprint {

class TextLines {
 public:
  /// Opens `path`; text after `comment` on a line is ignored (`'\0'`: no comments).
  TextLines(const std::string& path, char comment);

  /// The next line with a token on it, split at blanks; false at the end of the file.
  bool next(std::vector<std::string_view>& tokens);

  /// Throws InputError("<path>: line N: <problem>").
  [[noreturn]] void fail(const std::string& problem) const;

  /// `token` as a T (an integer or a floating-point type), or fail naming `what` was expected.
  template <typename T>
  T number(std::string_view token, const char* what) const {
    if (token.starts_with('+')) token.remove_prefix(1);  // from_chars takes no plus sign
    T value{};
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size())
      fail(std::string("expected ") + what + ", found '" + std::string(token.substr(0, 20)) + "'");
    return value;
  }

  /// The stream after the last line read, for a binary body after a text header.
  std::ifstream& stream() { return in_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  char comment_;
  std::ifstream in_;
  std::string line_;
  long number_ = 0;
};

}  // namespace shapeprint
