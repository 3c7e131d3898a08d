// The meshes of bench/alignment_testbed.tsv (the shared ones and libcgal-demo's), split once into
// a development and a validation half: the test bed of every benchmark that tunes on one half and
// reports on the other.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace shapeprint::bench {

/// One line of the list: half (dev, val), scanner setting, source (shared, cgal), path.
struct SetEntry {
  std::string half, scanner, source, path;
  std::string name() const { return std::filesystem::path(path).stem().string(); }
  /// The mesh file: under the shared data folder or libcgal-demo's extracted one.
  std::string file(const std::string& data, const std::string& cgal) const {
    return (source == "cgal" ? cgal : data) + "/" + path;
  }
};

inline std::vector<SetEntry> read_sets(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot read the list of sets");
  std::vector<SetEntry> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    SetEntry e;
    std::getline(fields, e.half, '\t');
    std::getline(fields, e.scanner, '\t');
    std::getline(fields, e.source, '\t');
    std::getline(fields, e.path, '\t');
    if (e.path.empty()) throw std::runtime_error(file + ": a line without four fields: " + line);
    out.push_back(e);
  }
  return out;
}

}  // namespace shapeprint::bench
