// The mesh files a labels.tsv lists (as ../shared/data/labels.tsv: a header row, then file and
// class in the first two tab-separated columns), for benchmarks over the labelled shapes.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace shapeprint::bench {

struct LabelledFile {
  std::string path;  ///< under the folder of the labels file
  std::string label;
};

/// In the file's order; std::runtime_error when it cannot be read.
inline std::vector<LabelledFile> labelled_files(const std::string& labels_file) {
  std::ifstream in(labels_file);
  if (!in) throw std::runtime_error(labels_file + ": cannot be read");
  const std::string dir = std::filesystem::path(labels_file).parent_path().string();
  std::vector<LabelledFile> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string file, label;
    if (std::getline(fields, file, '\t') && std::getline(fields, label, '\t'))
      out.push_back({dir + "/" + file, label});
  }
  return out;
}

}  // namespace shapeprint::bench
