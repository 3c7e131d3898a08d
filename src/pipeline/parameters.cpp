#include "shapeprint/pipeline/parameters.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shapeprint/hashing/rabin_hash.h"
#include "shapeprint/util/format.h"

namespace shapeprint {

namespace {

/// Relative defaults are rounded to 3 significant digits, so the same shape moved (whose size
/// differs in the last bits) resolves to the same header, and the stored values read well.
double round_significant(double x) {
  if (!(x > 0)) return x;
  const double scale = std::pow(10.0, std::floor(std::log10(x)) - 2);
  return std::round(x / scale) * scale;
}

}  // namespace

void make_fragile(ParameterRequest& request) {
  request.base.spin.alpha_bins = 8;
  request.base.spin.beta_bins = 12;
  request.base.spin.bits_per_bin = 3;
  request.base.spin.bin_step = 0.5;
  request.rho_fraction = 0.05;
  request.base.sampling.method = Sampler::Repulsion;
  request.base.sampling.repulsion_iterations = 0;
}

bool made_for_authentication(const FingerprintParams& params) {
  ParameterRequest fragile;
  make_fragile(fragile);
  const SpinImageOptions& want = fragile.base.spin;
  return params.spin.alpha_bins == want.alpha_bins && params.spin.beta_bins == want.beta_bins &&
         params.spin.bits_per_bin == want.bits_per_bin && params.spin.bin_step == want.bin_step;
}

void make_scan_preset(ParameterRequest& request) {
  request.delta_fraction = 0.011;
  request.rho_fraction = 0.075;
  request.base.sampling.method = Sampler::Repulsion;
}

void make_alignment_preset(ParameterRequest& request) {
  request.rho_fraction = 0.07;
  request.base.sampling.method = Sampler::Repulsion;
}

void make_fragments_preset(ParameterRequest& request) {
  request.rho_fraction = 0.1;
  request.base.sampling.method = Sampler::Repulsion;
}

double default_voxel_size(std::span<const Surface> surfaces) {
  return 0.01 * reference_diagonal(surfaces);
}

FingerprintParams resolve_parameters(const ParameterRequest& request, double reference_diagonal) {
  FingerprintParams p = request.base;
  if (request.sampler) p.sampling.method = *request.sampler;
  p.sampling.delta =
      request.delta.value_or(round_significant(request.delta_fraction * reference_diagonal));
  p.shingles.rho =
      request.rho.value_or(round_significant(request.rho_fraction * reference_diagonal));
  p.measure.spacing = request.quadrature_spacing.value_or(p.shingles.rho / 25.0);
  p.shingles.normal_radius = request.normal_radius.value_or(0.25 * p.shingles.rho);
  // Patches of a quarter of rho: shingles resolve connectivity at that size (shingle.h).
  p.measure.patch_size = 0.25 * p.shingles.rho;
  if (!(p.sampling.delta > 0)) throw std::invalid_argument("delta must be a positive length");
  if (!(p.shingles.rho > p.sampling.delta))
    throw std::invalid_argument("rho (" + significant(p.shingles.rho) + ") must exceed delta (" +
                                significant(p.sampling.delta) + ")");
  if (!(p.measure.spacing > 0) || !(p.shingles.normal_radius > 0))
    throw std::invalid_argument("quadrature spacing and normal radius must be positive");
  if (p.m <= 0)
    throw std::invalid_argument("m must be a positive number of permutations, not " +
                                std::to_string(p.m));
  if (p.m > kMaxFingerprintLength)
    throw std::invalid_argument("m (" + std::to_string(p.m) + ") must be at most " +
                                std::to_string(kMaxFingerprintLength) +
                                " (the .fp format's limit); choose a smaller m");
  if (p.spin.alpha_bins <= 0 || p.spin.beta_bins <= 0 || p.spin.bits_per_bin <= 0 ||
      p.spin.bits_per_bin > 16 || !(p.spin.bin_step > 0))
    throw std::invalid_argument("spin-image bins, bits per bin (1..16) and step must be positive");
  p.rabin.polynomial = RabinHash(p.rabin.bits, p.rabin.polynomial).polynomial();
  return p;
}

std::vector<FingerprintParams> resolve_scales(const ParameterRequest& request,
                                              const std::vector<double>& rhos,
                                              double reference_diagonal) {
  if (rhos.empty()) return {resolve_parameters(request, reference_diagonal)};
  std::vector<FingerprintParams> scales;
  for (double rho : rhos) {
    ParameterRequest one = request;
    one.rho = rho;
    scales.push_back(resolve_parameters(one, reference_diagonal));
  }
  return scales;
}

double reference_diagonal(std::span<const Surface* const> surfaces) {
  double diagonal = 0.0;
  for (const Surface* s : surfaces) diagonal = std::max(diagonal, bounding_box_diagonal(*s));
  return diagonal;
}

double reference_diagonal(std::span<const Surface> surfaces) {
  double diagonal = 0.0;
  for (const Surface& s : surfaces) diagonal = std::max(diagonal, bounding_box_diagonal(s));
  return diagonal;
}

}  // namespace shapeprint
