#include "png_canvas.h"

#include <stdexcept>

#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

PngCanvas::PngCanvas(int width, int height)
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height)),
      cr_(cairo_create(surface_)) {
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

PngCanvas::~PngCanvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void PngCanvas::text(double x, double y, const std::string& s, double size) {
  cairo_set_source_rgb(cr_, 0, 0, 0);
  cairo_set_font_size(cr_, size);
  cairo_move_to(cr_, x, y);
  cairo_show_text(cr_, s.c_str());
}

void PngCanvas::save(const std::string& path) {
  write_atomically(path, [&](const std::string& temporary) {
    const cairo_status_t status = cairo_surface_write_to_png(surface_, temporary.c_str());
    if (status != CAIRO_STATUS_SUCCESS)
      throw InputError(path,
                       std::string("cannot write the PNG: ") + cairo_status_to_string(status));
  });
}

std::string PngCanvas::png_bytes() const {
  std::string bytes;
  const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface_, append, &bytes);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cannot encode the PNG: ") +
                             cairo_status_to_string(status));
  return bytes;
}

}  // namespace shapeprint
