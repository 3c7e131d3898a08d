// The free-space test for range scans: a scanner saw empty space along each ray up to the
// surface it hit, so a correctly placed point of another scan cannot lie in front of that
// surface. Surfaces that fit each other in a wrong pose (a symmetric object's two sides, one
// leg laid on another) pass every closeness test, but put points where a scanner saw nothing.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// The points of a cloud one scanner saw, and where it stood (in the cloud's frame).
struct ScannerView {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::size_t first = 0, last = 0;  ///< points [first, last) of the cloud
};

/// The scan's own scanner, seeing all its points, when the scan has a viewpoint; else none.
std::vector<ScannerView> own_view(const Surface& scan);

/// Share of `points` (in the frame of `cloud`) that lie more than `tolerance` in front of the
/// nearest surface `view` saw along the rays within 1.5 of its median angular spacing, among the
/// points whose ray the view covered. With `normals` (one per point, same frame), points whose
/// surface the view would see at more than 75 degrees incidence are left out: scanners return
/// nothing from such surfaces, so their rays say nothing about them. 0 when fewer than 50 points
/// are covered.
double free_space_violation(const std::vector<Eigen::Vector3d>& points, const Surface& cloud,
                            const ScannerView& view, double tolerance,
                            const std::vector<Eigen::Vector3d>& normals = {});

}  // namespace shapeprint
