// Bounded resources: the estimates made before allocating match what the pipeline then makes,
// and a request beyond a limit is refused with advice.
#include <gtest/gtest.h>

#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/pipeline/resource_limits.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

FingerprintParams default_params(const Surface& surface) {
  return resolve_parameters(ParameterRequest{}, bounding_box_diagonal(surface));
}

}  // namespace

TEST(ResourceLimits, EstimatesMatchWhatThePipelineMakes) {
  for (const char* name : {"bunny/reconstruction/bun_zipper.ply", "bunny/scans/bun045.ply"}) {
    SHAPEPRINT_REQUIRE_DATA(path, name);
    const Surface surface = read_surface(path);
    const FingerprintParams params = default_params(surface);
    const SurfaceMeasure measure = build_surface_measure(surface, params.measure);
    FingerprintParams repulsion = params;
    repulsion.sampling.method = Sampler::Repulsion;
    const ShapeSignatures made = compute_signatures(surface, repulsion);
    const ShapeSignatures made_hard_core = compute_signatures(surface, params);
    const ResourceEstimate before = estimate_resources(surface, params);
    const ResourceEstimate after = estimate_resources(measure, params);
    std::printf(
        "%s: quadrature %.0f before, %d made; samples %.0f before, %.0f after, %zu made "
        "(repulsion), %zu (hard-core)\n",
        name, before.quadrature_points, measure.num_points(), before.samples, after.samples,
        made.samples.size(), made_hard_core.samples.size());
    // The measure's own figures are exact up to the stochastic rounding of the sample count;
    // hard-core thinning keeps within 20 % of it (sample_surface.h).
    EXPECT_EQ(after.quadrature_points, measure.num_points());
    EXPECT_NEAR(after.samples, static_cast<double>(made.samples.size()), 0.03 * after.samples);
    EXPECT_NEAR(after.samples, static_cast<double>(made_hard_core.samples.size()),
                0.2 * after.samples);
    EXPECT_EQ(after.min_hash_steps, after.samples * params.m);
    // Before the measure: meshes within a factor of two, clouds bounded by their point count.
    if (surface.is_point_cloud()) {
      EXPECT_EQ(before.quadrature_points, static_cast<double>(surface.vertices.size()));
      EXPECT_GE(before.quadrature_points, measure.num_points());
      EXPECT_EQ(before.samples, 0.0);  // a cloud's area is known only from its measure
    } else {
      EXPECT_GE(before.quadrature_points, 0.5 * measure.num_points());
      EXPECT_LE(before.quadrature_points, 2.0 * measure.num_points());
      EXPECT_NEAR(before.samples, after.samples, 0.01 * after.samples);
    }
  }
}

TEST(ResourceLimits, ARequestBeyondALimitIsRefusedBeforeSamplingAndUnlimitedLetsItThrough) {
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper.ply");
  const Surface surface = read_surface(path);
  const FingerprintParams params = default_params(surface);
  ResourceLimits tight;
  tight.max_samples = 1000;  // the default bunny fingerprint has about 2600 shingles
  std::size_t progress_calls = 0;
  const ShingleProgress progress = [&](std::size_t, std::size_t) { ++progress_calls; };
  try {
    fingerprint_surface(surface, params, nullptr, progress, tight);
    FAIL() << "no error";
  } catch (const ResourceError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(message.find("shingles (limit 1000)"), std::string::npos) << message;
    EXPECT_NE(message.find("choose a larger --delta"), std::string::npos) << message;
  }
  EXPECT_EQ(progress_calls, 0u);
  ResourceLimits small_memory;
  small_memory.max_memory_fraction = 1e-9;  // a few bytes of any machine
  EXPECT_THROW(fingerprint_surface(surface, params, nullptr, {}, small_memory), ResourceError);
  const Fingerprint lifted =
      fingerprint_surface(surface, params, nullptr, {}, ResourceLimits::unlimited());
  const Fingerprint plain = fingerprint_surface(surface, params);
  ASSERT_EQ(lifted.entries.size(), plain.entries.size());
  for (std::size_t j = 0; j < plain.entries.size(); ++j)
    EXPECT_EQ(lifted.entries[j].hash, plain.entries[j].hash);
}
