// Sample: n = ceil(A / (pi delta^2)) near-uniform points on the surface (paper, Section 3).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shapeprint/geometry/surface.h"
#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/geometry/surface_point.h"

namespace shapeprint {

enum class Sampler : std::uint8_t {
  Repulsion = 0,    ///< random area-weighted placement spread by particle repulsion (Turk 1992)
  PoissonDisk = 1,  ///< Open3D's sample elimination (Yuksel 2015); meshes only
  /// The same random placement at 3 times the count, thinned to points that outrank every other
  /// within a hard-core radius of about delta (Matern type II): spread without repulsion, so a
  /// sample that a re-saved copy places differently changes only its neighbours' choices.
  HardCore = 2,
};

std::string to_string(Sampler sampler);
Sampler sampler_from_string(const std::string& name);  ///< throws std::invalid_argument

struct SamplingOptions {
  double delta = 0.0;  ///< sample spacing (absolute length, > 0)
  /// Whole shapes default to hard-core: a moved copy re-saved at file precision keeps its
  /// samples (docs/accuracy.md). The scan presets choose repulsion, which alignment was tuned with.
  Sampler method = Sampler::HardCore;
  int repulsion_iterations = 20;  ///< relaxation steps (repulsion only); 0 keeps the placement
  bool operator==(const SamplingOptions&) const = default;
};

/// The anchor rule the measure is built with for these options: Plain when repulsion steps
/// follow the placement, else Stable (hard-core, and plain random placement as --fragile uses).
AnchorRule anchor_rule(const SamplingOptions& options);

/// Expected sample count ceil(area / (pi delta^2)).
std::size_t sample_count(double area, double delta);

/// Samples the surface. Repulsion is deterministic for a seed and independent of vertex/face order
/// and of rigid motion: every triangle (cloud point) draws its samples from a generator keyed by
/// its own shape, and the samples are ordered by those keys. The count equals sample_count() in
/// expectation (each element rounds its expected share stochastically). `seed` keys every draw.
/// HardCore keeps the same invariances; its count is within about 20 % of sample_count() (0.97
/// to 1.16 times on five shared meshes and a bunny scan at the whole-shape defaults): its radius
/// assumes Poisson candidates on a plane, and rounded counts are more regular and surfaces fold.
std::vector<SurfacePoint> sample_surface(const Surface& surface, const SurfaceMeasure& measure,
                                         const SamplingOptions& options, std::uint64_t seed = 1);

}  // namespace shapeprint
