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

/// Turns one-sided neighbour pairs into a symmetric CSR graph without duplicates.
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

/// Keys and phases from each node's distances r1 <= r2 to its two nearest *anchors*: key = hash
/// of floor(r1 / q) and floor(r2 / q), phase = frac(r1 / q), with q the (coarse) key quantum.
/// Anchors are the nodes where the bulge s = |x - local centroid within R| is largest within R (R =
/// 4 q), a property of the surface near them alone, so neither rigid motion nor reordering changes
/// the keys, float rounding of a re-saved file (~1e-7) shifts phases by only ~1e-5, and an edit
/// changes keys only near it. A surface without anchors (a plane, a sphere) falls back to its
/// area centroid as the only anchor.
void assign_keys(const std::vector<Eigen::Vector3d>& positions, SurfaceMeasure& measure) {
  const int nodes = static_cast<int>(positions.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < nodes; ++i) centroid += measure.node_areas[i] * positions[i];
  measure.centroid = centroid / measure.area;

  const double radius = 4 * measure.key_quantum;
  const Eigen::MatrixXd matrix = as_matrix(positions);
  const open3d::geometry::KDTreeFlann tree(matrix);
  std::vector<double> bulge(nodes);
  tbb::parallel_for(0, nodes, [&](int i) {
    std::vector<int> index;
    std::vector<double> d2;
    tree.SearchRadius(positions[i], radius, index, d2);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight = 0;
    for (int j : index)
      sum += measure.node_areas[j] * positions[j], weight += measure.node_areas[j];
    bulge[i] = weight > 0 ? (positions[i] - sum / weight).norm() : 0.0;
  });
  std::vector<char> is_anchor(nodes, 0);
  tbb::parallel_for(0, nodes, [&](int i) {
    // A node beaten by a graph neighbour inside the ball is no maximum within R: a cheap filter
    // that spares most nodes the second ball search.
    for (int e = measure.adjacency_offsets[i]; e < measure.adjacency_offsets[i + 1]; ++e) {
      const int j = measure.adjacency[e];
      if (bulge[j] > bulge[i] && (positions[j] - positions[i]).squaredNorm() <= radius * radius)
        return;
    }
    std::vector<int> index;
    std::vector<double> d2;
    tree.SearchRadius(positions[i], radius, index, d2);
    // A margin, so that two nodes tied up to float rounding are both not anchors, whatever the
    // order of the file: a strict comparison would pick one by rounding.
    const double margin = 1e-9 * radius;
    bool top = bulge[i] > margin;
    for (int j : index)
      if (j != i && bulge[j] > bulge[i] - margin) top = false;
    is_anchor[i] = top;
  });
  std::vector<Eigen::Vector3d> anchors;
  for (int i = 0; i < nodes; ++i)
    if (is_anchor[i]) anchors.push_back(positions[i]);
  if (anchors.empty()) anchors.push_back(measure.centroid);
  const Eigen::MatrixXd anchor_matrix = as_matrix(anchors);
  const open3d::geometry::KDTreeFlann anchor_tree(anchor_matrix);

  measure.node_keys.resize(nodes);
  measure.node_phases.resize(nodes);
  tbb::parallel_for(0, nodes, [&](int i) {
    // The distances to the two nearest anchors: the second tells apart the nodes at one distance
    // from the first, so few nodes share a key (and with it their generator).
    std::vector<int> index(2);
    std::vector<double> d2(2);
    const int found = anchor_tree.SearchKNN(positions[i], 2, index, d2);
    const double r1 = std::sqrt(d2[0]) / measure.key_quantum;
    const double r2 = found > 1 ? std::sqrt(d2[1]) / measure.key_quantum : 0.0;
    measure.node_phases[i] = r1 - std::floor(r1);
    measure.node_keys[i] =
        hash_combine(mix64(static_cast<std::uint64_t>(r1)), static_cast<std::uint64_t>(r2));
  });
}

void build_mesh_measure(const Surface& surface, const SurfaceMeasureOptions& options,
                        SurfaceMeasure& measure) {
  const int nt = static_cast<int>(surface.triangles.size());
  measure.node_areas.resize(nt);
  std::vector<Eigen::Vector3d> centres(nt);
  std::vector<int> splits(nt);
  tbb::parallel_for(0, nt, [&](int t) {
    const auto& tri = surface.triangles[t];
    const Eigen::Vector3d &a = surface.vertices[tri[0]], &b = surface.vertices[tri[1]],
                          &c = surface.vertices[tri[2]];
    measure.node_areas[t] = 0.5 * (b - a).cross(c - a).norm();
    centres[t] = (a + b + c) / 3.0;
    splits[t] = std::max(
        1, static_cast<int>(std::lround(std::sqrt(measure.node_areas[t]) / options.spacing)));
  });
  measure.area = std::accumulate(measure.node_areas.begin(), measure.node_areas.end(), 0.0);

  std::vector<int> first(nt + 1, 0);
  for (int t = 0; t < nt; ++t) first[t + 1] = first[t] + splits[t] * splits[t];
  const int np = first[nt];
  measure.points.resize(np);
  measure.normals.resize(np);
  measure.weights.resize(np);
  measure.node.resize(np);
  tbb::parallel_for(0, nt, [&](int t) {
    const auto& tri = surface.triangles[t];
    const Eigen::Vector3d &a = surface.vertices[tri[0]], &b = surface.vertices[tri[1]],
                          &c = surface.vertices[tri[2]];
    const Eigen::Vector3d normal = triangle_normal(surface, t);
    const int k = splits[t];
    const double weight = measure.node_areas[t] / (k * k);
    int out = first[t];
    // Sub-triangle centroids of the k x k split, in barycentric steps of 1/(3k): the upright
    // sub-triangles have (i, j) with i + j <= k - 1, the inverted ones i + j <= k - 2.
    auto emit = [&](double u, double v) {
      measure.points[out] = a + u * (b - a) + v * (c - a);
      measure.normals[out] = normal;
      measure.weights[out] = weight;
      measure.node[out] = t;
      ++out;
    };
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        emit((3 * i + 1) / (3.0 * k), (3 * j + 1) / (3.0 * k));
        if (i + j < k - 1) emit((3 * i + 2) / (3.0 * k), (3 * j + 2) / (3.0 * k));
      }
  });

  measure.vertex_normals.assign(surface.vertices.size(), Eigen::Vector3d::Zero());
  for (int t = 0; t < nt; ++t) {
    const auto& tri = surface.triangles[t];
    const Eigen::Vector3d weighted = measure.node_areas[t] * triangle_normal(surface, t);
    for (int k = 0; k < 3; ++k) measure.vertex_normals[tri[k]] += weighted;
  }
  for (auto& n : measure.vertex_normals) n.normalize();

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
  assign_keys(centres, measure);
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
  std::nth_element(nearest.begin(), nearest.begin() + np / 2, nearest.end());
  const double link_length = options.cloud_link_factor * nearest[np / 2];
  measure.cloud_smoothing_radius = link_length;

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

  measure.points = surface.vertices;
  measure.normals = surface.normals;
  measure.weights.resize(np);
  measure.node.resize(np);
  measure.node_areas.resize(np);
  std::vector<std::pair<int, int>> links;
  for (int i = 0; i < np; ++i) {
    measure.weights[i] = 0.5 * M_PI * link_length * link_length / kernel_sum[i];
    measure.node[i] = i;
    measure.node_areas[i] = measure.weights[i];
    for (std::size_t j = 1; j < knn[i].size(); ++j)
      if (std::sqrt(knn_d2[i][j]) <= link_length) links.emplace_back(i, knn[i][j]);
  }
  measure.area = std::accumulate(measure.node_areas.begin(), measure.node_areas.end(), 0.0);
  build_csr(np, links, measure);
  assign_keys(surface.vertices, measure);
}

}  // namespace

Eigen::Vector3d random_point_in_triangle(const Surface& surface, int t, double u, double v) {
  const auto& tri = surface.triangles[t];
  std::array<int, 3> corner{tri[0], tri[1], tri[2]};
  std::array<double, 3> opposite;
  for (int k = 0; k < 3; ++k)
    opposite[k] =
        (surface.vertices[corner[(k + 1) % 3]] - surface.vertices[corner[(k + 2) % 3]]).norm();
  // Rotate (keeping the winding) so the corner facing the longest edge comes first.
  int first =
      static_cast<int>(std::max_element(opposite.begin(), opposite.end()) - opposite.begin());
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
  measure.key_quantum =
      options.spacing > 0 ? options.spacing : bounding_box_diagonal(surface) * 1e-3;
  if (surface.is_point_cloud()) {
    build_cloud_measure(surface, options, measure);
  } else {
    build_mesh_measure(surface, options, measure);
  }
  measure.tree_data = as_matrix(measure.points);
  measure.tree = std::make_unique<open3d::geometry::KDTreeFlann>(measure.tree_data);
  return measure;
}

}  // namespace shapeprint
