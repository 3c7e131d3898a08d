#include "shapeprint/geometry/surface_measure.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "shapeprint/util/invariant_random.h"

namespace shapeprint {
namespace {

constexpr std::uint64_t kQuadraturePurpose = 0x71ad;

/// Turns per-node neighbour lists (possibly one-sided, with duplicates) into a symmetric CSR graph.
void build_csr(int num_nodes, std::vector<std::pair<int, int>>& edges, SurfaceMeasure& measure) {
  std::size_t one_way = edges.size();
  edges.reserve(2 * one_way);
  for (std::size_t i = 0; i < one_way; ++i) edges.emplace_back(edges[i].second, edges[i].first);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  measure.adjacency_offsets.assign(num_nodes + 1, 0);
  for (const auto& e : edges) ++measure.adjacency_offsets[e.first + 1];
  std::partial_sum(measure.adjacency_offsets.begin(), measure.adjacency_offsets.end(),
                   measure.adjacency_offsets.begin());
  measure.adjacency.resize(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) measure.adjacency[i] = edges[i].second;
}

Eigen::MatrixXd as_matrix(const std::vector<Eigen::Vector3d>& points) {
  Eigen::MatrixXd m(3, points.size());
  for (std::size_t i = 0; i < points.size(); ++i) m.col(i) = points[i];
  return m;
}

/// Makes keys distinctive: each node's key absorbs the sorted keys of its graph neighbours, so
/// congruent but differently surrounded elements (common on regular meshes and range grids) no
/// longer share their random draws. Still independent of element order and of rigid motion.
void refine_keys_with_neighbours(SurfaceMeasure& measure) {
  const int nodes = measure.num_nodes();
  std::vector<std::uint64_t> refined(nodes);
  tbb::parallel_for(0, nodes, [&](int i) {
    std::vector<std::uint64_t> around;
    for (int k = measure.adjacency_offsets[i]; k < measure.adjacency_offsets[i + 1]; ++k)
      around.push_back(measure.node_keys[measure.adjacency[k]]);
    std::sort(around.begin(), around.end());
    std::uint64_t key = measure.node_keys[i];
    for (std::uint64_t a : around) key = hash_combine(key, a);
    refined[i] = key;
  });
  measure.node_keys.swap(refined);
}

void build_mesh_measure(const Surface& surface, const SurfaceMeasureOptions& options,
                        SurfaceMeasure& measure) {
  const int nt = static_cast<int>(surface.triangles.size());
  measure.node_keys.resize(nt);
  measure.node_areas.resize(nt);
  tbb::parallel_for(0, nt, [&](int t) {
    const auto& tri = surface.triangles[t];
    const Eigen::Vector3d &a = surface.vertices[tri[0]], &b = surface.vertices[tri[1]],
                          &c = surface.vertices[tri[2]];
    measure.node_areas[t] = 0.5 * (b - a).cross(c - a).norm();
    measure.node_keys[t] = triangle_key(surface, t, measure.key_quantum);
  });

  // Triangles sharing an edge are adjacent.
  std::vector<std::pair<std::uint64_t, int>> edge_owner;
  edge_owner.reserve(3 * nt);
  for (int t = 0; t < nt; ++t) {
    const auto& tri = surface.triangles[t];
    for (int k = 0; k < 3; ++k) {
      auto lo = static_cast<std::uint64_t>(std::min(tri[k], tri[(k + 1) % 3]));
      auto hi = static_cast<std::uint64_t>(std::max(tri[k], tri[(k + 1) % 3]));
      edge_owner.emplace_back((lo << 32) | hi, t);
    }
  }
  std::sort(edge_owner.begin(), edge_owner.end());
  std::vector<std::pair<int, int>> links;
  for (std::size_t i = 0; i < edge_owner.size();) {
    std::size_t j = i;
    while (j < edge_owner.size() && edge_owner[j].first == edge_owner[i].first) ++j;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = a + 1; b < j; ++b)
        links.emplace_back(edge_owner[a].second, edge_owner[b].second);
    i = j;
  }
  build_csr(nt, links, measure);
  refine_keys_with_neighbours(measure);

  std::vector<int> counts(nt);
  const double density = 1.0 / (options.spacing * options.spacing);
  tbb::parallel_for(0, nt, [&](int t) {
    ElementRng rng = element_rng(options.seed, measure.node_keys[t], kQuadraturePurpose);
    counts[t] = std::max(1, stochastic_round(measure.node_areas[t] * density, rng));
  });
  std::vector<int> first(nt + 1, 0);
  std::partial_sum(counts.begin(), counts.end(), first.begin() + 1);
  const int np = first[nt];
  measure.points.resize(np);
  measure.normals.resize(np);
  measure.weights.resize(np);
  measure.node.resize(np);
  tbb::parallel_for(0, nt, [&](int t) {
    ElementRng rng = element_rng(options.seed, measure.node_keys[t], kQuadraturePurpose);
    uniform01(rng);  // the draw used for the count above
    const Eigen::Vector3d normal = triangle_normal(surface, t);
    for (int i = first[t]; i < first[t + 1]; ++i) {
      double u = uniform01(rng), v = uniform01(rng);
      measure.points[i] = random_point_in_triangle(surface, t, u, v);
      measure.normals[i] = normal;
      measure.weights[i] = measure.node_areas[t] / counts[t];
      measure.node[i] = t;
    }
  });
}

void build_cloud_measure(const Surface& surface, const SurfaceMeasureOptions& options,
                         SurfaceMeasure& measure) {
  const int np = static_cast<int>(surface.vertices.size());
  const int k = std::min(options.cloud_neighbours, np - 1);
  const Eigen::MatrixXd coordinates = as_matrix(surface.vertices);  // the tree keeps a view
  open3d::geometry::KDTreeFlann tree(coordinates);
  std::vector<std::vector<int>> knn(np);
  std::vector<std::vector<double>> knn_d2(np);
  tbb::parallel_for(0, np, [&](int i) {
    tree.SearchKNN(surface.vertices[i], k + 1, knn[i], knn_d2[i]);  // includes i itself
  });
  std::vector<double> nearest(np);
  for (int i = 0; i < np; ++i) nearest[i] = std::sqrt(knn_d2[i].size() > 1 ? knn_d2[i][1] : 0.0);
  std::vector<double> sorted = nearest;
  std::nth_element(sorted.begin(), sorted.begin() + np / 2, sorted.end());
  const double link_length = options.cloud_link_factor * sorted[np / 2];

  measure.points = surface.vertices;
  measure.normals = surface.normals;
  measure.weights.resize(np);
  measure.node.resize(np);
  measure.node_keys.resize(np);
  measure.node_areas.resize(np);
  // Each point stands for 1 / (local density), the density estimated with the kernel
  // 1 - d^2/L^2 over the disc of radius L = link length (its integral over the plane is
  // pi L^2 / 2). A smooth kernel avoids the lattice error a plain count has on range grids.
  std::vector<double> kernel_sum(np);
  tbb::parallel_for(0, np, [&](int i) {
    std::vector<int> idx;
    std::vector<double> d2;
    tree.SearchRadius(surface.vertices[i], link_length, idx, d2);
    double sum = 0;
    for (double d : d2) sum += std::max(0.0, 1.0 - d / (link_length * link_length));
    kernel_sum[i] = std::max(sum, 1.0);
  });
  std::vector<std::pair<int, int>> links;
  for (int i = 0; i < np; ++i) {
    measure.weights[i] = 0.5 * M_PI * link_length * link_length / kernel_sum[i];
    measure.node[i] = i;
    measure.node_areas[i] = measure.weights[i];
    std::array<double, 3> lengths{};
    for (int j = 0; j < 3 && j + 1 < static_cast<int>(knn_d2[i].size()); ++j)
      lengths[j] = std::sqrt(knn_d2[i][j + 1]);
    measure.node_keys[i] = length_key(lengths, measure.key_quantum);
    for (std::size_t j = 1; j < knn[i].size(); ++j)
      if (std::sqrt(knn_d2[i][j]) <= link_length) links.emplace_back(i, knn[i][j]);
  }
  build_csr(np, links, measure);
  refine_keys_with_neighbours(measure);
  refine_keys_with_neighbours(measure);
}

}  // namespace

std::uint64_t triangle_key(const Surface& surface, int t, double quantum) {
  const auto& tri = surface.triangles[t];
  std::array<double, 3> lengths;
  for (int k = 0; k < 3; ++k)
    lengths[k] = (surface.vertices[tri[(k + 1) % 3]] - surface.vertices[tri[(k + 2) % 3]]).norm();
  return length_key(lengths, quantum);
}

Eigen::Vector3d random_point_in_triangle(const Surface& surface, int t, double u, double v) {
  const auto& tri = surface.triangles[t];
  std::array<int, 3> corner{tri[0], tri[1], tri[2]};
  std::array<double, 3> opposite;
  for (int k = 0; k < 3; ++k)
    opposite[k] =
        (surface.vertices[corner[(k + 1) % 3]] - surface.vertices[corner[(k + 2) % 3]]).norm();
  // Rotate (keeping the winding) so the corner facing the longest edge comes first.
  int first = static_cast<int>(std::max_element(opposite.begin(), opposite.end()) - opposite.begin());
  std::rotate(corner.begin(), corner.begin() + first, corner.end());
  if (u + v > 1.0) {
    u = 1.0 - u;
    v = 1.0 - v;
  }
  const Eigen::Vector3d& a = surface.vertices[corner[0]];
  return a + u * (surface.vertices[corner[1]] - a) + v * (surface.vertices[corner[2]] - a);
}

Eigen::Vector3d triangle_normal(const Surface& surface, int t) {
  const auto& tri = surface.triangles[t];
  const Eigen::Vector3d& a = surface.vertices[tri[0]];
  return (surface.vertices[tri[1]] - a).cross(surface.vertices[tri[2]] - a).normalized();
}

SurfaceMeasure build_surface_measure(const Surface& surface, const SurfaceMeasureOptions& options) {
  SurfaceMeasure measure;
  // Keys must be fine enough to be mostly distinct, yet coarse enough that float rounding of a
  // moved and re-saved file (~1e-7 relative) rarely crosses a quantum boundary.
  const double scale = options.spacing > 0 ? options.spacing : bounding_box_diagonal(surface) * 1e-3;
  measure.key_quantum = scale * 1e-2;
  if (surface.is_point_cloud()) {
    build_cloud_measure(surface, options, measure);
  } else {
    build_mesh_measure(surface, options, measure);
  }
  measure.area = std::accumulate(measure.node_areas.begin(), measure.node_areas.end(), 0.0);
  measure.tree_data = as_matrix(measure.points);
  measure.tree = std::make_unique<open3d::geometry::KDTreeFlann>(measure.tree_data);
  return measure;
}

}  // namespace shapeprint
