// Class labels for a shape collection: a tab-separated file with a header row naming a `file`
// (or `name`) column and a `class` (or `label`) column, like ../shared/data/labels.tsv. Shapes
// are matched by name, the file name without folders and extension.
#pragma once

#include <map>
#include <string>

namespace shapeprint {

/// Shape name -> label. Throws InputError naming `path` for a missing file, no such columns, a
/// short row, or two rows giving one name different labels.
std::map<std::string, std::string> read_labels(const std::string& path);

}  // namespace shapeprint
