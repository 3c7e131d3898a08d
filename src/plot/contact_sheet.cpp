#include "shapeprint/plot/contact_sheet.h"

#include <algorithm>

#include "png_canvas.h"
#include "shape_view.h"
#include "shapeprint/util/format.h"

namespace shapeprint {
namespace {

constexpr int kColumns = 4;
constexpr double kCell = 240, kMargin = 16, kTop = 44, kCaption = 30;

}  // namespace

void write_contact_sheet_png(const std::string& path, const std::string& title,
                             const std::vector<Thumbnail>& thumbnails) {
  const int n = static_cast<int>(thumbnails.size());
  const int columns = std::min(kColumns, std::max(1, n)), rows = (n + kColumns - 1) / kColumns;
  PngCanvas canvas(static_cast<int>(columns * (kCell + kMargin) + kMargin),
                   static_cast<int>(kTop + std::max(1, rows) * (kCell + kCaption + kMargin)));
  cairo_t* cr = canvas.cr();
  canvas.text(kMargin, 28, title, 15);
  for (int k = 0; k < n; ++k) {
    const double x = kMargin + (k % kColumns) * (kCell + kMargin),
                 y = kTop + (k / kColumns) * (kCell + kCaption + kMargin);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_rectangle(cr, x, y, kCell, kCell);
    cairo_stroke(cr);
    draw_shape_view(cr, thumbnails[k].points, x, y, kCell);
    canvas.text(x, y + kCell + 18, fit_columns(thumbnails[k].caption, 40), 11);
  }
  canvas.save(path);
}

}  // namespace shapeprint
