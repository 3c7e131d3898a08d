// Internal to the picture writers: one shape's points drawn in a square cell, seen along their
// smallest principal axis (the largest across), so that moved copies look alike.
#pragma once

#include <cairo.h>

#include <Eigen/Core>
#include <vector>

namespace shapeprint {

/// Draws `points` into the `cell` x `cell` square whose top left corner is (x0, y0); nearer
/// points darker and drawn over farther ones.
void draw_shape_view(cairo_t* cr, const std::vector<Eigen::Vector3d>& points, double x0, double y0,
                     double cell);

}  // namespace shapeprint
