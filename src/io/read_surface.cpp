#include "shapeprint/io/read_surface.h"

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/PointCloudIO.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <queue>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "open3d_quiet.h"
#include "read_3mf.h"
#include "read_gltf.h"
#include "read_obj.h"
#include "read_off.h"
#include "read_pcd.h"
#include "read_ply.h"
#include "read_stl.h"
#include "shapeprint/geometry/point_grid.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"

namespace shapeprint {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool is_mesh_format(const std::string& ext) {
  return ext == ".ply" || ext == ".obj" || ext == ".off" || ext == ".stl" || ext == ".gltf" ||
         ext == ".glb" || ext == ".3mf";
}

bool is_cloud_format(const std::string& ext) {
  return ext == ".ply" || ext == ".pcd" || ext == ".xyz" || ext == ".xyzn" || ext == ".pts";
}

void check_finite(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  // Beyond this, squared distances and the fourth powers in covariances overflow.
  constexpr double kLargest = 1e50;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InputError(path, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
    }
    if (points[i].cwiseAbs().maxCoeff() > kLargest) {
      throw InputError(path, "vertex " + std::to_string(i) + " has a coordinate beyond ±" +
                                 significant(kLargest) + " (" +
                                 significant(points[i].cwiseAbs().maxCoeff()) +
                                 "); rescale the file");
    }
  }
}

// A cloud is taken for a single view when its propagated normals have a mean longer than this
// (a closed surface: about 0; the bunny scans: 0.26-0.78) ...
constexpr double kPropagatedMeanNormal = 0.15;
// ... and, oriented along their dominant axis, a mean longer than this (a sphere: 0.5; the bunny
// scans: about 0.75).
constexpr double kSingleViewMeanNormal = 0.6;

constexpr int kGraphNeighbours = 6;  // of each point, in the graph orientation walks over

/// Unoriented PCA normals over each point's k nearest points (itself included), and for each
/// point its kGraphNeighbours nearest others (-1 where there are fewer), flat.
std::vector<Eigen::Vector3d> pca_normals(const std::vector<Eigen::Vector3d>& points, int k,
                                         std::vector<int>& neighbours) {
  const int n = static_cast<int>(points.size());
  const double spacing = median_neighbour_distance(points);
  const PointGrid grid(points, 2 * spacing);
  // A disc of this radius holds about k points of a surface sampled at `spacing`.
  const double start = spacing * std::sqrt(0.5 * k);
  std::vector<Eigen::Vector3d> normals(n);
  neighbours.assign(static_cast<std::size_t>(n) * kGraphNeighbours, -1);
  tbb::enumerable_thread_specific<std::vector<std::pair<double, int>>> scratch;
  tbb::parallel_for(0, n, [&](int i) {
    std::vector<std::pair<double, int>>& near = scratch.local();
    grid.nearest_k(points[i], std::max(k, kGraphNeighbours + 1), near, start);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int m = 0; m < std::min<int>(k, near.size()); ++m) mean += points[near[m].second];
    mean /= std::min<int>(k, near.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (int m = 0; m < std::min<int>(k, near.size()); ++m) {
      const Eigen::Vector3d d = points[near[m].second] - mean;
      scatter += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(scatter);
    normals[i] = solver.eigenvectors().col(0).normalized();
    int* out = &neighbours[static_cast<std::size_t>(i) * kGraphNeighbours];
    for (std::size_t m = 0, kept = 0; m < near.size() && kept < kGraphNeighbours; ++m)
      if (near[m].second != i) out[kept++] = near[m].second;
  });
  return normals;
}

/// Hoppe's orientation: propagate along a minimum spanning tree of the neighbour graph, weighted
/// 1 - |n_i . n_j| so that the walk crosses where normals agree; each connected piece is then
/// turned to face away from the cloud's centroid on the whole.
void propagate_orientation(const std::vector<Eigen::Vector3d>& points,
                           const std::vector<int>& neighbours,
                           std::vector<Eigen::Vector3d>& normals) {
  const int n = static_cast<int>(points.size());
  // The neighbour lists made symmetric, as CSR.
  std::vector<int> offsets(n + 1, 0);
  for (int i = 0; i < n; ++i)
    for (int m = 0; m < kGraphNeighbours; ++m)
      if (const int j = neighbours[i * kGraphNeighbours + m]; j >= 0)
        ++offsets[i + 1], ++offsets[j + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<int> graph(offsets[n]), fill(offsets.begin(), offsets.end() - 1);
  for (int i = 0; i < n; ++i)
    for (int m = 0; m < kGraphNeighbours; ++m)
      if (const int j = neighbours[i * kGraphNeighbours + m]; j >= 0)
        graph[fill[i]++] = j, graph[fill[j]++] = i;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= n;
  std::vector<char> done(n, 0);
  using Edge = std::tuple<double, int, int>;  // weight, to, from
  std::priority_queue<Edge, std::vector<Edge>, std::greater<>> heap;
  std::vector<int> piece;
  for (int start = 0; start < n; ++start) {
    if (done[start]) continue;
    piece.clear();
    heap.emplace(0.0, start, start);
    while (!heap.empty()) {
      const auto [w, to, from] = heap.top();
      heap.pop();
      if (done[to]) continue;
      done[to] = 1;
      piece.push_back(to);
      if (normals[to].dot(normals[from]) < 0) normals[to] = -normals[to];
      for (int e = offsets[to]; e < offsets[to + 1]; ++e)
        if (const int next = graph[e]; !done[next])
          heap.emplace(1.0 - std::abs(normals[to].dot(normals[next])), next, to);
    }
    double outward = 0;
    for (int i : piece) outward += normals[i].dot(points[i] - centroid);
    if (outward < 0)
      for (int i : piece) normals[i] = -normals[i];
  }
}

/// Returns whether the cloud is a single view (a viewpoint given, or recognised as one).
bool orient_cloud_normals(open3d::geometry::PointCloud& cloud,
                          const std::optional<Eigen::Vector3d>& viewpoint, int neighbours) {
  std::vector<int> graph;
  cloud.normals_ = pca_normals(cloud.points_, neighbours, graph);
  if (viewpoint) {
    for (std::size_t i = 0; i < cloud.points_.size(); ++i)
      if (cloud.normals_[i].dot(*viewpoint - cloud.points_[i]) < 0)
        cloud.normals_[i] = -cloud.normals_[i];
    return true;
  }
  propagate_orientation(cloud.points_, graph, cloud.normals_);
  // A closed surface's normals sum to about zero; a single-view range scan's do not, and every
  // point of it faces the scanner. Propagation over the neighbour graph can flip whole regions of
  // a scan across thin parts (ears) or gaps, so a cloud that looks like a single view gets each
  // normal oriented along the dominant normal axis instead: the view direction, up to
  // perspective.
  const double n = static_cast<double>(cloud.normals_.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& normal : cloud.normals_) {
    mean += normal;
    scatter += normal * normal.transpose();
  }
  Eigen::Vector3d axis =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(2);
  if (axis.dot(mean) < 0) axis = -axis;
  double along = 0;
  for (const auto& normal : cloud.normals_) along += std::abs(normal.dot(axis));
  if (!(mean.norm() > kPropagatedMeanNormal * n && along > kSingleViewMeanNormal * n)) return false;
  for (auto& normal : cloud.normals_)
    if (normal.dot(axis) < 0) normal = -normal;
  return true;
}

/// The points of a cloud file: PLY and PCD by shapeprint's readers, XYZ, XYZN and PTS by
/// Open3D's; `viewpoint` gets a PCD file's VIEWPOINT.
std::vector<Eigen::Vector3d> read_cloud_points(const std::string& path, const std::string& ext,
                                               std::optional<Eigen::Vector3d>& viewpoint) {
  if (ext == ".pcd") {
    PcdCloud cloud = read_pcd(path);
    viewpoint = cloud.viewpoint;
    return std::move(cloud.points);
  }
  open3d::geometry::PointCloud cloud;
  open3d::io::ReadPointCloudOption read_options;
  read_options.remove_nan_points = false;
  read_options.remove_infinite_points = false;
  if (!open3d::io::ReadPointCloud(path, cloud, read_options))
    throw InputError(path, "cannot parse the file as a point cloud (malformed or truncated)");
  return std::move(cloud.points_);
}

/// A file that exists, is not a folder and is not empty, else InputError.
void require_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such file", ErrorKind::MissingFile);
  if (fs::is_directory(path, ec)) throw InputError(path, "is a directory, not a mesh file");
  if (fs::file_size(path, ec) == 0) throw InputError(path, "file is empty");
}

std::array<double, 3> coordinates(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

struct CoordinateHash {
  std::size_t operator()(const std::array<double, 3>& c) const {
    std::size_t h = 0;
    for (double x : c) h = h * 1000003u ^ std::hash<double>{}(x);
    return h;
  }
};

}  // namespace

Surface make_cloud(std::vector<Eigen::Vector3d> points, const std::string& name,
                   const ReadOptions& options) {
  open3d::geometry::PointCloud cloud;
  cloud.points_ = std::move(points);
  if (cloud.points_.empty()) throw InputError(name, "contains no points");
  check_finite(name, cloud.points_);
  if (cloud.points_.size() < 10) {
    throw InputError(name, "has only " + std::to_string(cloud.points_.size()) +
                               " points; a point cloud needs at least 10");
  }
  if (!(cloud.GetMaxBound() - cloud.GetMinBound()).any())
    throw InputError(name, "all points lie in one place");
  const bool single_view =
      orient_cloud_normals(cloud, options.viewpoint, options.normal_neighbours);

  Surface surface;
  surface.single_view = single_view;
  surface.viewpoint = options.viewpoint;
  surface.name = name;
  surface.vertices = std::move(cloud.points_);
  surface.normals = std::move(cloud.normals_);
  return surface;
}

Surface make_mesh(std::vector<Eigen::Vector3d> vertices, std::vector<Eigen::Vector3i> triangles,
                  const std::string& name) {
  if (vertices.empty()) throw InputError(name, "contains no vertices");
  if (triangles.empty()) throw InputError(name, "contains no triangles");
  check_finite(name, vertices);
  const int nv = static_cast<int>(vertices.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    if (triangles[f].minCoeff() < 0 || triangles[f].maxCoeff() >= nv)
      throw InputError(name, "face " + std::to_string(f) + " refers to a vertex out of range");
  open3d::geometry::TriangleMesh mesh;
  mesh.vertices_ = vertices;
  mesh.triangles_ = std::move(triangles);
  mesh.RemoveDuplicatedVertices();
  mesh.RemoveDegenerateTriangles();
  mesh.RemoveUnreferencedVertices();

  Surface surface;
  surface.name = name;
  surface.vertices = std::move(mesh.vertices_);
  surface.triangles = std::move(mesh.triangles_);
  // Cleaning keeps coordinates as they are, so each input vertex finds its kept one by value.
  std::unordered_map<std::array<double, 3>, int, CoordinateHash> kept;
  for (std::size_t i = 0; i < surface.vertices.size(); ++i)
    kept.emplace(coordinates(surface.vertices[i]), static_cast<int>(i));
  surface.input_index.resize(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const auto it = kept.find(coordinates(vertices[i]));
    surface.input_index[i] = it == kept.end() ? -1 : it->second;
  }
  if (surface.triangles.empty() || !(mesh_area(surface) > 0.0)) {
    throw InputError(name, "mesh is degenerate (zero surface area)");
  }
  return surface;
}

Surface read_surface(const std::string& path, const ReadOptions& options) {
  quiet_open3d();
  require_file(path);
  const std::string ext = lower_extension(path);
  if (!is_mesh_format(ext) && !is_cloud_format(ext)) {
    throw InputError(path,
                     "unsupported format '" + ext +
                         "' (meshes: ply obj off stl gltf glb 3mf; clouds: ply pcd xyz xyzn pts)");
  }
  if (!is_mesh_format(ext)) {
    std::optional<Eigen::Vector3d> file_viewpoint;
    std::vector<Eigen::Vector3d> points = read_cloud_points(path, ext, file_viewpoint);
    ReadOptions cloud_options = options;
    if (!cloud_options.viewpoint) cloud_options.viewpoint = file_viewpoint;
    return make_cloud(std::move(points), path, cloud_options);
  }

  MeshArrays arrays = read_mesh_arrays(path);
  if (arrays.triangles.empty() && ext == ".ply")
    return make_cloud(std::move(arrays.vertices), path, options);
  return make_mesh(std::move(arrays.vertices), std::move(arrays.triangles), path);
}

namespace {

/// A plate of copies of one object has one name for every part: number each of them ("bolt #1",
/// "bolt #2") so that a listing tells them apart.
void number_repeated_names(std::vector<MeshPart>& parts) {
  std::map<std::string, int> uses, seen;
  for (const MeshPart& p : parts) ++uses[p.name];
  for (MeshPart& p : parts)
    if (uses[p.name] > 1) p.name += " #" + std::to_string(++seen[p.name]);
}

}  // namespace

MeshArrays read_mesh_arrays(const std::string& path) {
  require_file(path);
  const std::string ext = lower_extension(path);
  if (!is_mesh_format(ext))
    throw InputError(path, "unsupported mesh format '" + ext + "' (ply obj off stl gltf glb 3mf)");
  // Open3D's readers crash or leak on malformed meshes (docs/reliability.md), and Debian's sends
  // OBJ to assimp, several times slower (docs/performance.md): shapeprint reads meshes itself.
  MeshArrays out;
  if (ext == ".off")
    read_off(path, out.vertices, out.triangles);
  else if (ext == ".ply")
    read_ply(path, out.vertices, out.triangles);
  else if (ext == ".obj")
    read_obj(path, out.vertices, out.triangles);
  else if (ext == ".gltf" || ext == ".glb")
    read_gltf(path, out.vertices, out.triangles, out.parts);
  else if (ext == ".3mf")
    read_3mf(path, out.vertices, out.triangles, out.parts);
  else
    read_stl(path, out.vertices, out.triangles);
  number_repeated_names(out.parts);
  return out;
}

}  // namespace shapeprint
