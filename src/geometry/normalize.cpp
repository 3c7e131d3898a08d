#include "shapeprint/geometry/normalize.h"

#include <cmath>
#include <stdexcept>

#include "shapeprint/util/error.h"

namespace shapeprint {

std::string to_string(Normalization n) {
  switch (n) {
    case Normalization::None:
      return "none";
    case Normalization::Diagonal:
      return "diagonal";
    case Normalization::Area:
      return "area";
  }
  return "unknown";
}

Normalization normalization_from_string(const std::string& name) {
  if (name == "none") return Normalization::None;
  if (name == "diagonal") return Normalization::Diagonal;
  if (name == "area") return Normalization::Area;
  throw std::invalid_argument("unknown normalisation '" + name + "' (none, diagonal or area)");
}

Surface normalized(const Surface& surface, Normalization mode) {
  if (mode == Normalization::None) return surface;
  if (mode == Normalization::Area && surface.is_point_cloud())
    throw InputError(surface.name,
                     "a point cloud has no triangle area; use --normalize diagonal for scans");
  const double size = mode == Normalization::Diagonal ? bounding_box_diagonal(surface)
                                                      : std::sqrt(mesh_area(surface));
  if (!(size > 0) || !std::isfinite(size))
    throw InputError(surface.name, "shape has zero size and cannot be normalised");
  Surface out = surface;
  for (Eigen::Vector3d& v : out.vertices) v /= size;
  return out;
}

}  // namespace shapeprint
