// Bounded resources: what fingerprinting a surface will need, estimated before the pipeline
// allocates it, so that an absurd request fails at once with advice instead of exhausting the
// machine (a progress bar counting to 10^13 shingles, or std::bad_alloc).
#pragma once

#include <string>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

/// Estimated sizes of one fingerprint computation.
struct ResourceEstimate {
  double quadrature_points = 0;
  double samples = 0;         ///< shingles; 0 when not known yet (a cloud before its measure)
  double min_hash_steps = 0;  ///< samples x m permutation evaluations
  double bytes = 0;           ///< peak memory of the pipeline's own arrays
};

/// What the pipeline refuses. The defaults let through anything a two-core machine finishes in
/// minutes to an hour (10^7 shingles is about 4000 times a default whole-object fingerprint;
/// 10^11 min-hash steps take about two minutes); unlimited() lets everything through.
struct ResourceLimits {
  double max_samples = 1e7;
  double max_quadrature_points = 2e8;
  double max_min_hash_steps = 1e11;
  double max_memory_fraction = 0.5;  ///< of the machine's physical memory
  static ResourceLimits unlimited();
};

/// Thrown when a request exceeds a limit: "<file>: <what it needs> ...; <which parameter to
/// change, and in which direction>".
class ResourceError : public InputError {
 public:
  ResourceError(const std::string& file, const std::string& problem)
      : InputError(file, problem, ErrorKind::Resource) {}
};

/// Before the measure is built: a mesh's quadrature points from its triangles' sizes (within a
/// factor of two of the measure's), a cloud's as its point count (an upper bound); samples from
/// the mesh area (0 for a cloud, whose area is known only from its measure).
ResourceEstimate estimate_resources(const Surface& surface, const FingerprintParams& params);
/// Once the measure is built: every figure from its points and area (samples: the paper's
/// sample_count(), which hard-core sampling meets within 20 %).
ResourceEstimate estimate_resources(const SurfaceMeasure& measure, const FingerprintParams& params);

/// Throws ResourceError naming `name` when `estimate` exceeds a limit.
void require_within_limits(const std::string& name, const ResourceEstimate& estimate,
                           const FingerprintParams& params, const ResourceLimits& limits);

}  // namespace shapeprint
