// The spin image of one shingle of a surface measure: what the spin-image and surface-measure
// tests compare.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "shapeprint/geometry/project_to_surface.h"
#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/shingles/shingle.h"
#include "shapeprint/signatures/spin_image.h"

namespace shapeprint::fixtures {

/// A shingle's spin image and its quantised signature.
struct Patch {
  std::vector<double> image;
  Signature signature;
};

/// The spin image of the shingle of radius rho centred at `where` projected onto the surface.
inline Patch patch_at(const SurfaceMeasure& measure, const Eigen::Vector3d& where, double rho,
                      const SpinImageOptions& options) {
  ShingleExtractor extractor(measure);
  SurfacePoint c = project_to_surface(measure, where);
  const Shingle& shingle = extractor.extract(c, rho);
  Eigen::Vector3d n = shingle_normal(measure, shingle, rho / 4, c.normal);
  Patch p;
  p.image = spin_image(measure, shingle, n, options);
  p.signature = quantise_spin_image(p.image, options);
  return p;
}

/// The L1 distance of two equally long vectors.
inline double l1(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d += std::abs(a[i] - b[i]);
  return d;
}

}  // namespace shapeprint::fixtures
