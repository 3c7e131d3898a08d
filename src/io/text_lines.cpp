#include "text_lines.h"

namespace shapeprint {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

}  // namespace

TextLines::TextLines(const std::string& path, char comment)
    : path_(path), comment_(comment), in_(path, std::ios::binary) {
  if (!in_) throw InputError(path, "cannot open the file", ErrorKind::UnreadableFile);
}

bool TextLines::next(std::vector<std::string_view>& tokens) {
  while (std::getline(in_, line_)) {
    ++number_;
    if (comment_ != '\0')
      if (const auto at = line_.find(comment_); at != std::string::npos) line_.resize(at);
    tokens.clear();
    std::size_t i = 0;
    while (i < line_.size()) {
      while (i < line_.size() && is_blank(line_[i])) ++i;
      const std::size_t start = i;
      while (i < line_.size() && !is_blank(line_[i])) ++i;
      if (i > start) tokens.emplace_back(line_.data() + start, i - start);
    }
    if (!tokens.empty()) return true;
  }
  return false;
}

void TextLines::fail(const std::string& problem) const {
  throw InputError(path_, "line " + std::to_string(number_) + ": " + problem);
}

}  // namespace shapeprint
