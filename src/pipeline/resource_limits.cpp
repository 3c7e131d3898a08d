#include "shapeprint/pipeline/resource_limits.h"

#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "shapeprint/util/format.h"

namespace shapeprint {
namespace {

// Bytes per element of the pipeline's arrays (measured with sizeof on the types involved,
// rounded up for allocator overhead): a quadrature point carries position, normal, weight,
// patch, key, phase, local centroid and a grid slot; a sample its point, normal, spin image,
// signature and hash.
constexpr double kBytesPerQuadraturePoint = 125;
constexpr double kBytesPerSample = 320;
constexpr double kBytesPerEntry = 64;

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page)
                               : std::numeric_limits<double>::infinity();
}

ResourceEstimate finish(double quadrature_points, double area, const FingerprintParams& params) {
  ResourceEstimate e;
  e.quadrature_points = quadrature_points;
  const double delta = params.sampling.delta;
  e.samples = area / (M_PI * delta * delta);
  e.min_hash_steps = e.samples * params.m;
  const double bins = params.spin.alpha_bins * params.spin.beta_bins;
  e.bytes = quadrature_points * kBytesPerQuadraturePoint +
            e.samples * (kBytesPerSample + 8 * bins) + params.m * kBytesPerEntry;
  return e;
}

}  // namespace

ResourceLimits ResourceLimits::unlimited() {
  const double inf = std::numeric_limits<double>::infinity();
  return {inf, inf, inf, inf};
}

ResourceEstimate estimate_resources(const Surface& surface, const FingerprintParams& params) {
  const double spacing = params.measure.spacing;
  if (surface.is_point_cloud())
    return finish(static_cast<double>(surface.vertices.size()), 0.0, params);
  // The measure's rule (surface_measure.h): a triangle at least half a spacing wide gets k x k
  // points, smaller ones merge with their neighbours into about one point per spacing squared.
  double area = 0, points = 0;
  for (const Eigen::Vector3i& t : surface.triangles) {
    const Eigen::Vector3d& a = surface.vertices[t[0]];
    const double triangle =
        0.5 * (surface.vertices[t[1]] - a).cross(surface.vertices[t[2]] - a).norm();
    const double size = std::sqrt(triangle) / spacing;
    area += triangle;
    points += size < 0.5 ? size * size : std::pow(std::max(1.0, std::round(size)), 2);
  }
  return finish(points, area, params);
}

ResourceEstimate estimate_resources(const SurfaceMeasure& measure,
                                    const FingerprintParams& params) {
  return finish(measure.num_points(), measure.area, params);
}

void require_within_limits(const std::string& name, const ResourceEstimate& estimate,
                           const FingerprintParams& params, const ResourceLimits& limits) {
  const std::string lift = " (or lift the limits: --allow-large)";
  if (estimate.quadrature_points > limits.max_quadrature_points)
    throw ResourceError(name, "needs about " + significant(estimate.quadrature_points) +
                                  " quadrature points (limit " +
                                  significant(limits.max_quadrature_points) + ") at spacing " +
                                  significant(params.measure.spacing) +
                                  "; choose a larger --rho or --quadrature-spacing" + lift);
  if (estimate.samples > limits.max_samples)
    throw ResourceError(name, "needs about " + significant(estimate.samples) + " shingles (limit " +
                                  significant(limits.max_samples) +
                                  ") at delta = " + significant(params.sampling.delta) +
                                  "; choose a larger --delta" + lift);
  if (estimate.min_hash_steps > limits.max_min_hash_steps)
    throw ResourceError(
        name, "needs about " + significant(estimate.min_hash_steps) + " min-hash steps (limit " +
                  significant(limits.max_min_hash_steps) + ") for " +
                  significant(estimate.samples) + " shingles at m = " + std::to_string(params.m) +
                  "; choose a smaller --m or a larger --delta" + lift);
  const double memory = limits.max_memory_fraction * physical_memory_bytes();
  if (estimate.bytes > memory)
    throw ResourceError(name, "needs about " + significant(estimate.bytes / 1e9) +
                                  " GB of memory (limit " + significant(memory / 1e9) +
                                  " GB); choose a larger --delta or --rho, "
                                  "or a smaller --m" +
                                  lift);
}

}  // namespace shapeprint
