// A contact sheet: thumbnails of several shapes side by side, each captioned, as PNG — what
// `duplicates --png` draws for each group of related files.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace shapeprint {

struct Thumbnail {
  std::string caption;                  ///< drawn under the picture (cut to fit)
  std::vector<Eigen::Vector3d> points;  ///< the shape's vertices or a sample of them
};

/// One picture per thumbnail, up to four in a row: the points seen along their smallest principal
/// axis (the largest across), so that moved copies look alike; nearer points darker. Throws
/// InputError naming `path` when it cannot be written.
void write_contact_sheet_png(const std::string& path, const std::string& title,
                             const std::vector<Thumbnail>& thumbnails);

}  // namespace shapeprint
