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

#include "shapeprint/util/invariant_random.h"

namespace shapeprint {
namespace {

constexpr std::uint64_t kPlacementPurpose = 0x5a3b;

std::vector<SurfacePoint> random_placement(const Surface& surface, const SurfaceMeasure& measure,
                                           const SamplingOptions& options) {
  const double expected = static_cast<double>(sample_count(measure.area, options.delta));
  const int nodes = measure.num_nodes();
  std::vector<std::vector<SurfacePoint>> per_node(nodes);
  tbb::parallel_for(0, nodes, [&](int t) {
    ElementRng rng = element_rng(options.seed, measure.node_keys[t], kPlacementPurpose);
    // Stochastic rounding of the expected count; the phase shifts the uniform draw so nodes that
    // share a key (and so a generator) still round independently.
    const double lambda = expected * measure.node_areas[t] / measure.area;
    const double u = std::fmod(uniform01(rng) + measure.node_phases[t], 1.0);
    const int count = static_cast<int>(lambda) + (u < lambda - std::floor(lambda) ? 1 : 0);
    for (int i = 0; i < count; ++i) {
      SurfacePoint p;
      p.node = t;
      if (surface.is_point_cloud()) {
        p.position = measure.points[t];
        p.normal = measure.normals[t];
      } else {
        // The phase also shifts the position draws, so the nodes of a shell differ.
        const double phase = measure.node_phases[t];
        const double bu = std::fmod(uniform01(rng) + phase, 1.0);
        const double bv = std::fmod(uniform01(rng) + 0.6180339887498949 * phase, 1.0);
        p.position = random_point_in_triangle(surface, t, bu, bv);
        p.normal = triangle_normal(surface, t);
      }
      per_node[t].push_back(p);
    }
  });
  // Order by key, not by file order, so every later step sees the same sequence.
  std::vector<int> order(nodes);
  for (int t = 0; t < nodes; ++t) order[t] = t;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(measure.node_keys[a], measure.node_phases[a]) <
           std::tie(measure.node_keys[b], measure.node_phases[b]);
  });
  std::vector<SurfacePoint> samples;
  for (int t : order) samples.insert(samples.end(), per_node[t].begin(), per_node[t].end());
  return samples;
}

/// One Jacobi step of Turk's repulsion: every sample is pushed by neighbours closer than 2 delta
/// (force falling linearly to zero), moved in its tangent plane and projected back on the surface.
void repulse(const Surface& surface, const SurfaceMeasure& measure, double delta,
             std::vector<SurfacePoint>& samples) {
  const double radius = 2.0 * delta;
  Eigen::MatrixXd positions(3, samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) positions.col(i) = samples[i].position;
  open3d::geometry::KDTreeFlann tree(positions);
  std::vector<SurfacePoint> moved(samples.size());
  tbb::parallel_for(std::size_t{0}, samples.size(), [&](std::size_t i) {
    std::vector<int> idx;
    std::vector<double> d2;
    const SurfacePoint& s = samples[i];
    tree.SearchRadius(s.position, radius, idx, d2);
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < idx.size(); ++k) {
      if (static_cast<std::size_t>(idx[k]) == i || d2[k] <= 0) continue;
      double d = std::sqrt(d2[k]);
      force += (1.0 - d / radius) * (s.position - samples[idx[k]].position) / d;
    }
    force -= force.dot(s.normal) * s.normal;
    Eigen::Vector3d step = 0.5 * delta * force;
    double length = step.norm();
    if (length > 0.5 * delta) step *= 0.5 * delta / length;
    moved[i] = project_to_surface(surface, measure, s.position + step);
  });
  samples.swap(moved);
}

std::vector<SurfacePoint> poisson_disk(const Surface& surface, const SurfaceMeasure& measure,
                                       const SamplingOptions& options) {
  if (surface.is_point_cloud()) {
    throw std::invalid_argument(surface.name +
                                ": the poisson-disk sampler needs a triangle mesh; use repulsion");
  }
  open3d::geometry::TriangleMesh mesh;
  mesh.vertices_ = surface.vertices;
  mesh.triangles_ = surface.triangles;
  open3d::utility::random::Seed(static_cast<int>(options.seed & 0x7fffffff));
  auto cloud = mesh.SamplePointsPoissonDisk(sample_count(measure.area, options.delta), 5.0);
  std::vector<SurfacePoint> samples(cloud->points_.size());
  tbb::parallel_for(std::size_t{0}, samples.size(), [&](std::size_t i) {
    samples[i] = project_to_surface(surface, measure, cloud->points_[i]);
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
                                         const SamplingOptions& options) {
  if (!(options.delta > 0)) throw std::invalid_argument("sample spacing delta must be positive");
  if (options.method == Sampler::PoissonDisk) return poisson_disk(surface, measure, options);
  std::vector<SurfacePoint> samples = random_placement(surface, measure, options);
  for (int it = 0; it < options.repulsion_iterations; ++it)
    repulse(surface, measure, options.delta, samples);
  return samples;
}

}  // namespace shapeprint
