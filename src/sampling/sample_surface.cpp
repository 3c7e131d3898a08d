#include "shapeprint/sampling/sample_surface.h"

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/utility/Random.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "shapeprint/geometry/point_grid.h"
#include "shapeprint/geometry/project_to_surface.h"
#include "shapeprint/util/invariant_random.h"

namespace shapeprint {
namespace {

constexpr std::uint64_t kPlacementPurpose = 0x5a3b;

constexpr double kHardCoreOversampling = 3.0;

/// Random placement of `oversampling` times sample_count() points; with `priorities`, each
/// sample also gets a rank in [0, 1) from its point's generator, for hard_core().
std::vector<SurfacePoint> random_placement(const SurfaceMeasure& measure,
                                           const SamplingOptions& options, std::uint64_t seed,
                                           double oversampling = 1.0,
                                           std::vector<double>* priorities = nullptr) {
  const double expected =
      oversampling * static_cast<double>(sample_count(measure.area, options.delta));
  const int points = measure.num_points();
  std::vector<std::vector<SurfacePoint>> per_point(points);
  std::vector<std::vector<double>> per_point_priority(priorities ? points : 0);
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
    // from a direction fixed by the surface (towards the nearest anchor), so the draw turns with
    // the shape.
    const Eigen::Vector3d& t = measure.tangents[i];
    const Eigen::Vector3d b = measure.normals[i].cross(t);
    const double reach = std::sqrt(measure.weights[i] / M_PI);
    for (int k = 0; k < count; ++k) {
      const double r = reach * std::sqrt(std::fmod(uniform01(rng) + phase, 1.0));
      const double angle = 2 * M_PI * std::fmod(uniform01(rng) + 0.6180339887498949 * phase, 1.0);
      per_point[i].push_back(project_to_surface(
          measure, measure.points[i] + r * (std::cos(angle) * t + std::sin(angle) * b)));
      if (priorities)
        per_point_priority[i].push_back(
            std::fmod(uniform01(rng) + std::numbers::sqrt2 * phase, 1.0));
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
  for (int i : order) {
    samples.insert(samples.end(), per_point[i].begin(), per_point[i].end());
    if (priorities)
      priorities->insert(priorities->end(), per_point_priority[i].begin(),
                         per_point_priority[i].end());
  }
  return samples;
}

/// Matern type II thinning: a candidate stays when none within `radius` ranks higher (or ranks
/// alike and comes earlier). Each
/// choice depends only on the candidates near it, so a changed candidate changes only those.
std::vector<SurfacePoint> hard_core(const std::vector<SurfacePoint>& candidates,
                                    const std::vector<double>& priority, double radius) {
  std::vector<Eigen::Vector3d> positions(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) positions[i] = candidates[i].position;
  const PointGrid grid(positions, radius);
  std::vector<char> keep(candidates.size(), 1);  // not vector<bool>: written by several threads
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t i) {
    grid.visit_ball(positions[i], radius, [&](int j, double) {
      // Equal ranks (two anchors nearest to each other draw alike) go to the one earlier in the
      // key order, so both cannot stay.
      const std::size_t other = static_cast<std::size_t>(j);
      if (other != i &&
          (priority[other] > priority[i] || (priority[other] == priority[i] && other < i)))
        keep[i] = 0;
    });
  });
  std::vector<SurfacePoint> kept;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (keep[i]) kept.push_back(candidates[i]);
  return kept;
}

/// The hard-core radius that would keep sample_count() in expectation for Poisson candidates on
/// a plane: with k = oversampling, a
/// candidate survives with probability (1 - e^-x) / x, x = k * (r / delta)^2, so x solves
/// (1 - e^-x) / x = 1 / k (2.82 for k = 3, r = 0.97 delta).
double hard_core_radius(double delta, double oversampling) {
  double x = oversampling;
  for (int it = 0; it < 60; ++it) x = oversampling * (1 - std::exp(-x));
  return delta * std::sqrt(x / oversampling);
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
  switch (sampler) {
    case Sampler::Repulsion:
      return "repulsion";
    case Sampler::PoissonDisk:
      return "poisson-disk";
    case Sampler::HardCore:
      return "hard-core";
  }
  return "?";
}

Sampler sampler_from_string(const std::string& name) {
  if (name == "repulsion") return Sampler::Repulsion;
  if (name == "poisson-disk") return Sampler::PoissonDisk;
  if (name == "hard-core") return Sampler::HardCore;
  throw std::invalid_argument("unknown sampler '" + name +
                              "' (repulsion, poisson-disk, hard-core)");
}

AnchorRule anchor_rule(const SamplingOptions& options) {
  return options.method == Sampler::Repulsion && options.repulsion_iterations > 0
             ? AnchorRule::Plain
             : AnchorRule::Stable;
}

std::size_t sample_count(double area, double delta) {
  return static_cast<std::size_t>(std::ceil(area / (M_PI * delta * delta)));
}

std::vector<SurfacePoint> sample_surface(const Surface& surface, const SurfaceMeasure& measure,
                                         const SamplingOptions& options, std::uint64_t seed) {
  if (!(options.delta > 0)) throw std::invalid_argument("sample spacing delta must be positive");
  if (options.method == Sampler::PoissonDisk) return poisson_disk(surface, measure, options, seed);
  if (options.method == Sampler::HardCore) {
    std::vector<double> priority;
    const std::vector<SurfacePoint> candidates =
        random_placement(measure, options, seed, kHardCoreOversampling, &priority);
    return hard_core(candidates, priority, hard_core_radius(options.delta, kHardCoreOversampling));
  }
  std::vector<SurfacePoint> samples = random_placement(measure, options, seed);
  for (int it = 0; it < options.repulsion_iterations; ++it)
    repulse(measure, options.delta, samples);
  return samples;
}

}  // namespace shapeprint
