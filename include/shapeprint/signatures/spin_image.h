// Signatures: the spin image of a shingle (Johnson 1997) with the paper's map
//   alpha = sqrt(|y|^2 - <n, y>^2),  beta = <n, y / |y|>,  y = x - p_i,
// integrated over the shingle's area-weighted quadrature points, then quantised to a bit string.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/shingles/shingle.h"
#include "shapeprint/signatures/signature.h"

namespace shapeprint {

/// What a spin image's second coordinate measures.
enum class SpinBeta : std::uint8_t {
  Angle = 0,   ///< the paper's beta = <n, y / |y|>, in [-1, 1]
  Height = 1,  ///< Johnson's signed height beta = <n, y> / rho, in [-1, 1]
};
std::string to_string(SpinBeta beta);
/// Throws std::invalid_argument for a name other than "angle" or "height".
SpinBeta spin_beta_from_string(const std::string& name);

struct SpinImageOptions {
  // Defaults chosen by bench/signature_defaults (docs/parameters.md): alpha bins must stay wider
  // than the ~delta offset between corresponding samples of two samplings of one surface.
  int alpha_bins = 4;    ///< bins over alpha in [0, rho]
  int beta_bins = 6;     ///< bins over beta in [-1, 1]
  int bits_per_bin = 2;  ///< quantised levels per bin: 2^bits
  /// Quantisation step, in units of the mean bin mass 1/(alpha_bins * beta_bins): a bin holding
  /// fraction v of the shingle's area gets level min(2^bits - 1, floor(v * bins / bin_step)).
  double bin_step = 1.0;
  SpinBeta beta = SpinBeta::Angle;  ///< measured on scans in docs/accuracy.md (section 5)

  bool operator==(const SpinImageOptions&) const = default;
};

/// Fraction of the shingle's area in each (alpha, beta) bin, alpha-major, with bilinear
/// interpolation between bin centres. Sums to 1 (within 1e-6: the shares are single precision).
/// `normal` is the shingle's normal (shingle_normal), alpha runs over [0, shingle.rho].
std::vector<double> spin_image(const SurfaceMeasure& measure, const Shingle& shingle,
                               const Eigen::Vector3d& normal, const SpinImageOptions& options);

/// Bits per bin, packed little-endian into bytes: the signature string that gets hashed.
Signature quantise_spin_image(const std::vector<double>& image, const SpinImageOptions& options);

/// Area-weighted mean normal of the shingle points within `radius` of its centre, oriented like
/// `reference`; a smoothed normal that depends on the surface, not on its triangulation.
Eigen::Vector3d shingle_normal(const SurfaceMeasure& measure, const Shingle& shingle, double radius,
                               const Eigen::Vector3d& reference);

}  // namespace shapeprint
