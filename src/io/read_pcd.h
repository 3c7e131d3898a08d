// The PCD reader shapeprint uses instead of Open3D's, which reads an uninitialised size from a
// header line without a value (docs/reliability.md: fuzzing found runs that hang or run out of
// memory).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace shapeprint {

struct PcdCloud {
  std::vector<Eigen::Vector3d> points;
  /// The VIEWPOINT line's translation (the scanner position), when the header has one.
  std::optional<Eigen::Vector3d> viewpoint;
};

/// Reads the x, y, z fields of a Point Cloud Library PCD file (DATA ascii, binary or
/// binary_compressed; fields of any TYPE, SIZE and COUNT; other fields skipped). Throws
/// InputError naming the file (and, in the header, the line) for a missing or malformed header
/// line, counts that disagree or exceed the file's size, a truncated or corrupt body.
PcdCloud read_pcd(const std::string& path);

}  // namespace shapeprint
