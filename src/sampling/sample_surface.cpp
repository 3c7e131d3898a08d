#include "shapeprint/sampling/sample_surface.h"

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/utility/Random.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "shapeprint/geometry/point_grid.h"
#include "shapeprint/geometry/project_to_surface.h"
#include "shapeprint/util/invariant_random.h"

namespace shapeprint {
namespace {

constexpr std::uint64_t kPlacementPurpose = 0x5a3b;

/// A unit tangent at point i that turns with the shape: towards the area centroid of the points
/// near it (SurfaceMeasure::local_centroids), or any perpendicular on a flat spot.
Eigen::Vector3d tangent_direction(const SurfaceMeasure& measure, int i) {
  const Eigen::Vector3d& n = measure.normals[i];
  if (n.isZero()) return n;  // a fold without a normal: no tangent plane to draw in
  Eigen::Vector3d t = measure.local_centroids[i] - measure.points[i];
  t -= t.dot(n) * n;
  if (t.norm() > 1e-9 * measure.key_quantum) return t.normalized();
  return n.unitOrthogonal();
}

std::vector<SurfacePoint> random_placement(const SurfaceMeasure& measure,
                                           const SamplingOptions& options, std::uint64_t seed) {
  const double expected = static_cast<double>(sample_count(measure.area, options.delta));
  const int points = measure.num_points();
  std::vector<std::vector<SurfacePoint>> per_point(points);
  tbb::parallel_for(0, points, [&](int i) {
    ElementRng rng = element_rng(seed, measure.keys[i], kPlacementPurpose);
    // Stochastic rounding of the expected count; the phase shifts the uniform draw so points
    // that share a key (and so a generator) still round differently. It is not stretched: every
    // point has a rounding threshold, so a shift of the draws by e makes about e of all points
    // (not of the samples) gain or lose one, and float rounding of a re-saved file must stay
    // harmless.
    const double lambda = expected * measure.weights[i] / measure.area;
    const double phase = measure.phases[i];
    const double u = std::fmod(uniform01(rng) + phase, 1.0);
    const int count = static_cast<int>(lambda) + (u < lambda - std::floor(lambda) ? 1 : 0);
    if (count == 0) return;
    // Each sample lands in the disc of the point's area around it, at a polar position measured
    // from a direction fixed by the surface, so the draw turns with the shape.
    const Eigen::Vector3d t = tangent_direction(measure, i);
    const Eigen::Vector3d b = measure.normals[i].cross(t);
    const double reach = std::sqrt(measure.weights[i] / M_PI);
    for (int k = 0; k < count; ++k) {
      const double r = reach * std::sqrt(std::fmod(uniform01(rng) + phase, 1.0));
      const double angle = 2 * M_PI * std::fmod(uniform01(rng) + 0.6180339887498949 * phase, 1.0);
      per_point[i].push_back(project_to_surface(
          measure, measure.points[i] + r * (std::cos(angle) * t + std::sin(angle) * b)));
    }
  });
  // Order by key, not by file order, so every later step sees the same sequence. Two anchors
  // nearest to each other share key and phase; their areas tell them apart.
  std::vector<int> order(points);
  for (int i = 0; i < points; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(measure.keys[a], measure.phases[a], measure.weights[a]) <
           std::tie(measure.keys[b], measure.phases[b], measure.weights[b]);
  });
  std::vector<SurfacePoint> samples;
  for (int i : order) samples.insert(samples.end(), per_point[i].begin(), per_point[i].end());
  return samples;
}

/// One Jacobi step of Turk's repulsion: every sample is pushed by neighbours closer than 2 delta
/// (force falling linearly to zero), moved in its tangent plane and projected back on the surface.
void repulse(const SurfaceMeasure& measure, double delta, std::vector<SurfacePoint>& samples) {
  const double radius = 2.0 * delta;
  std::vector<Eigen::Vector3d> positions(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) positions[i] = samples[i].position;
  const PointGrid grid(positions, radius);
  std::vector<SurfacePoint> moved(samples.size());
  tbb::parallel_for(std::size_t{0}, samples.size(), [&](std::size_t i) {
    const SurfacePoint& s = samples[i];
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    grid.visit_ball(s.position, radius, [&](int j, double d2) {
      if (static_cast<std::size_t>(j) == i || d2 <= 0) return;
      const double d = std::sqrt(d2);
      force += (1.0 - d / radius) * (s.position - positions[j]) / d;
    });
    force -= force.dot(s.normal) * s.normal;
    Eigen::Vector3d step = 0.5 * delta * force;
    double length = step.norm();
    if (length > 0.5 * delta) step *= 0.5 * delta / length;
    moved[i] = project_to_surface(measure, s.position + step);
  });
  samples.swap(moved);
}

std::vector<SurfacePoint> poisson_disk(const Surface& surface, const SurfaceMeasure& measure,
                                       const SamplingOptions& options, std::uint64_t seed) {
  if (surface.is_point_cloud()) {
    throw std::invalid_argument(surface.name +
                                ": the poisson-disk sampler needs a triangle mesh; use repulsion");
  }
  open3d::geometry::TriangleMesh mesh;
  mesh.vertices_ = surface.vertices;
  mesh.triangles_ = surface.triangles;
  open3d::utility::random::Seed(static_cast<int>(seed & 0x7fffffff));
  auto cloud = mesh.SamplePointsPoissonDisk(sample_count(measure.area, options.delta), 5.0);
  std::vector<SurfacePoint> samples(cloud->points_.size());
  tbb::parallel_for(std::size_t{0}, samples.size(), [&](std::size_t i) {
    samples[i] = project_to_surface(measure, cloud->points_[i]);
  });
  return samples;
}

}  // namespace

std::string to_string(Sampler sampler) {
  return sampler == Sampler::Repulsion ? "repulsion" : "poisson-disk";
}

Sampler sampler_from_string(const std::string& name) {
  if (name == "repulsion") return Sampler::Repulsion;
  if (name == "poisson-disk") return Sampler::PoissonDisk;
  throw std::invalid_argument("unknown sampler '" + name + "' (repulsion, poisson-disk)");
}

std::size_t sample_count(double area, double delta) {
  return static_cast<std::size_t>(std::ceil(area / (M_PI * delta * delta)));
}

std::vector<SurfacePoint> sample_surface(const Surface& surface, const SurfaceMeasure& measure,
                                         const SamplingOptions& options, std::uint64_t seed) {
  if (!(options.delta > 0)) throw std::invalid_argument("sample spacing delta must be positive");
  if (options.method == Sampler::PoissonDisk) return poisson_disk(surface, measure, options, seed);
  std::vector<SurfacePoint> samples = random_placement(measure, options, seed);
  for (int it = 0; it < options.repulsion_iterations; ++it)
    repulse(measure, options.delta, samples);
  return samples;
}

}  // namespace shapeprint
