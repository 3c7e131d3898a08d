#include "shapeprint/geometry/separate_pieces.h"

#include <open3d/geometry/TriangleMesh.h>

#include <algorithm>
#include <numeric>

namespace shapeprint {

std::vector<Surface> separate_pieces(const Surface& mesh, double min_area_share, int max_pieces) {
  if (mesh.is_point_cloud() || max_pieces < 2) return {};
  open3d::geometry::TriangleMesh o3d;
  o3d.vertices_ = mesh.vertices;
  o3d.triangles_ = mesh.triangles;
  const auto [cluster_of, sizes, areas] = o3d.ClusterConnectedTriangles();
  if (areas.size() < 2) return {};
  const double total = std::accumulate(areas.begin(), areas.end(), 0.0);
  std::vector<int> first(areas.size(), -1);  // each cluster's first triangle, to break ties
  for (std::size_t t = cluster_of.size(); t-- > 0;) first[cluster_of[t]] = static_cast<int>(t);
  std::vector<int> order;
  for (std::size_t c = 0; c < areas.size(); ++c)
    if (areas[c] >= min_area_share * total) order.push_back(static_cast<int>(c));
  if (order.size() < 2) return {};
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return areas[a] != areas[b] ? areas[a] > areas[b] : first[a] < first[b];
  });
  if (static_cast<int>(order.size()) > max_pieces) order.resize(max_pieces);

  std::vector<Surface> pieces;
  std::vector<int> vertex_in_piece(mesh.vertices.size(), -1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    Surface piece;
    std::vector<int> sources;  // mesh vertices of this piece, to reset after it
    piece.name = mesh.name + " piece " + std::to_string(k + 1);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (cluster_of[t] != order[k]) continue;
      Eigen::Vector3i triangle;
      for (int c = 0; c < 3; ++c) {
        int& index = vertex_in_piece[mesh.triangles[t][c]];
        if (index < 0) {
          index = static_cast<int>(piece.vertices.size());
          sources.push_back(mesh.triangles[t][c]);
          piece.vertices.push_back(mesh.vertices[mesh.triangles[t][c]]);
        }
        triangle[c] = index;
      }
      piece.triangles.push_back(triangle);
    }
    for (int v : sources) vertex_in_piece[v] = -1;
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

}  // namespace shapeprint
