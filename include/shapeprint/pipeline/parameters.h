// Turning what the user asked for into absolute parameters shared by every shape of a command.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// delta and rho are lengths. Unset ones default to fractions of a reference bounding-box
/// diagonal; derived lengths (quadrature spacing, normal radius) default to multiples of delta.
struct ParameterRequest {
  std::optional<double> delta;               ///< absolute sample spacing
  std::optional<double> rho;                 ///< absolute shingle radius
  double delta_fraction = 0.01;              ///< default delta = 1 % of the diagonal
  double rho_fraction = 0.25;                ///< default rho = 25 % of the diagonal
  std::optional<double> quadrature_spacing;  ///< default rho / 25 (~2000 points per shingle)
  std::optional<double> normal_radius;       ///< default rho / 4
  std::optional<Sampler> sampler;            ///< default base.sampling.method, set by presets
  FingerprintParams base;                    ///< all other fields are taken from here
};

/// The fragile preset for mesh authentication (paper, Section 5): finer spin images (8 x 12 bins,
/// 3 bits per bin, step 0.5) and a default rho of 5 % of the diagonal, so that noise changes
/// most signatures while an edit changes only the shingles that touch it.
/// Sampling is plain random placement (no repulsion steps): they spread the change of one sample (a
/// coordinate rounded differently when a moved copy is re-saved) over its neighbours
/// (docs/accuracy.md).
void make_fragile(ParameterRequest& request);

/// Whether `params` have the fragile preset's spin images, which authentication needs: at the
/// whole-shape defaults an edit changes too few signatures to be seen.
bool made_for_authentication(const FingerprintParams& params);

/// The range-scan preset: default delta 1.1 % and rho 7.5 % of the diagonal, so that shingles fit
/// inside partial overlaps (docs/parameters.md: at the whole-shape defaults virtual scans of one
/// mesh resemble each other about equally whatever their overlap). Repulsion sampling.
void make_scan_preset(ParameterRequest& request);

/// The preset of `align`: rho 7 % of the largest scan's diagonal (delta stays 1 %), measured on
/// the bunny scans (docs/alignment.md). Repulsion sampling, which its acceptance was tuned with.
void make_alignment_preset(ParameterRequest& request);

/// The preset of `fragments`: rho 10 % of the diagonal, so that shingles are small enough to lie
/// on a fracture face, which is a fraction of a fragment. Repulsion sampling.
void make_fragments_preset(ParameterRequest& request);

/// The registration voxel `align` and `fragments` default to: 1 % of reference_diagonal().
double default_voxel_size(std::span<const Surface> surfaces);

/// Resolves `request` against `reference_diagonal` (use reference_diagonal() for several shapes).
/// Throws std::invalid_argument for non-positive lengths or rho <= delta.
FingerprintParams resolve_parameters(const ParameterRequest& request, double reference_diagonal);

/// A multi-scale parameter set: one per shingle radius in `rhos` (every other field shared), or
/// just resolve_parameters(request, ...) when `rhos` is empty.
std::vector<FingerprintParams> resolve_scales(const ParameterRequest& request,
                                              const std::vector<double>& rhos,
                                              double reference_diagonal);

/// The diagonal relative defaults refer to: the largest bounding-box diagonal among `surfaces`, so
/// partial scans of one object share the scale of its most complete view.
double reference_diagonal(std::span<const Surface> surfaces);
double reference_diagonal(std::span<const Surface* const> surfaces);

}  // namespace shapeprint
