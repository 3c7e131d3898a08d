// Internal to the picture writers: a white cairo canvas with a sans-serif font, saved as PNG.
#pragma once

#include <cairo.h>

#include <string>

namespace shapeprint {

class PngCanvas {
 public:
  PngCanvas(int width, int height);
  ~PngCanvas();
  PngCanvas(const PngCanvas&) = delete;
  PngCanvas& operator=(const PngCanvas&) = delete;

  cairo_t* cr() const { return cr_; }
  /// Black text of `size` points with its baseline starting at (x, y).
  void text(double x, double y, const std::string& s, double size);
  /// Throws InputError naming `path` when the file cannot be written.
  void save(const std::string& path);
  /// The picture as the bytes of a PNG file.
  std::string png_bytes() const;

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

}  // namespace shapeprint
