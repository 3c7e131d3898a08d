#include "shapeprint/plot/thumbnail.h"

#include <stdexcept>

#include "png_canvas.h"
#include "shape_view.h"

namespace shapeprint {

std::string thumbnail_png(const std::vector<Eigen::Vector3d>& points, int size) {
  if (size < 16 || size > 2048)
    throw std::invalid_argument("a thumbnail is 16 to 2048 pixels square");
  PngCanvas canvas(size, size);
  draw_shape_view(canvas.cr(), points, 0, 0, size);
  return canvas.png_bytes();
}

}  // namespace shapeprint
