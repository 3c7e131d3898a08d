#include "shapeprint/io/read_labels.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, '\t')) out.push_back(field);
  if (!line.empty() && line.back() == '\t') out.emplace_back();
  return out;
}

int column(const std::vector<std::string>& header, std::initializer_list<const char*> names) {
  for (const char* name : names)
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

std::map<std::string, std::string> read_labels(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the labels file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "labels file is empty");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = split_tabs(line);
  const int file = column(header, {"file", "name"}), label = column(header, {"class", "label"});
  if (file < 0 || label < 0)
    throw InputError(path, "labels file needs a header row with 'file' and 'class' columns");
  std::map<std::string, std::string> out;
  for (int row = 2; std::getline(in, line); ++row) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> f = split_tabs(line);
    if (static_cast<int>(f.size()) <= std::max(file, label))
      throw InputError(path, "line " + std::to_string(row) + " has too few columns");
    const std::string name = std::filesystem::path(f[file]).stem().string();
    auto [it, inserted] = out.emplace(name, f[label]);
    if (!inserted && it->second != f[label])
      throw InputError(path, "line " + std::to_string(row) + ": '" + name + "' is labelled both '" +
                                 it->second + "' and '" + f[label] + "'");
  }
  return out;
}

}  // namespace shapeprint
