// A virtual range scanner: single-view point clouds of any mesh, each in its own scanner frame
// with its ground-truth pose, so every mesh becomes a scan-alignment and overlap test case.
// Open3D 0.16's ray casting finds no hits in Debian's build, so visibility comes from a z-buffer
// over a dense uniform sample of the surface.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "shapeprint/geometry/surface.h"

namespace shapeprint::fixtures {

struct VirtualScannerOptions {
  int views_around = 8;            ///< viewpoints evenly around the vertical (z) axis ...
  double elevation_deg = 15;       ///< ... at this elevation
  int views_above = 2;             ///< plus these from above (elevation 60 deg, azimuths apart)
  double distance = 1.5;           ///< scanner to the bounding-box centre, in diagonals
  int resolution = 240;            ///< pixels across the field of view (which holds the whole mesh)
  double noise = 0.0005;           ///< range noise, standard deviation in diagonals
  double sample_spacing = 0.0015;  ///< spacing of the dense surface sample, in diagonals
  double max_incidence_deg = 80;   ///< surfaces seen more obliquely return nothing
  std::uint64_t seed = 1;
};

/// The scanner issue 29 describes: the defaults at 320 pixels with range noise 2e-4.
inline VirtualScannerOptions fine_scanner() {
  VirtualScannerOptions o;
  o.resolution = 320;
  o.noise = 0.0002;
  return o;
}

struct VirtualScan {
  std::string name;            ///< "<mesh name>_view<k>"
  Surface scan;                ///< points only, in the scanner frame (scanner at the origin,
                               ///< looking along +z)
  Eigen::Isometry3d to_world;  ///< scanner frame -> the mesh's frame
};

/// One scan per viewpoint of `options`. Throws std::invalid_argument for a surface without
/// triangles.
std::vector<VirtualScan> virtual_scans(const Surface& mesh, const VirtualScannerOptions& options);

}  // namespace shapeprint::fixtures
