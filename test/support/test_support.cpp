#include "test_support.h"

#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/t/geometry/RaycastingScene.h>
#include <sys/wait.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>

#include "shapeprint/io/read_scan_poses.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/parameters.h"

#ifndef SHAPEPRINT_DEFAULT_DATA_DIR
#define SHAPEPRINT_DEFAULT_DATA_DIR ""
#endif

namespace shapeprint::fixtures {

std::string data_dir() {
  const char* env = std::getenv("SHAPEPRINT_DATA");
  std::string dir = env && *env ? env : SHAPEPRINT_DEFAULT_DATA_DIR;
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) ? dir : std::string();
}

std::optional<std::string> data_file(const std::string& relative) {
  const std::string dir = data_dir();
  if (dir.empty()) return std::nullopt;
  std::string path = (std::filesystem::path(dir) / relative).string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  return path;
}

bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

Eigen::Isometry3d random_rigid_motion(std::uint64_t seed, double translation) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uni(-translation, translation);
  Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  q.normalize();
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = q.toRotationMatrix();
  motion.translation() = Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
  return motion;
}

Surface shuffled(const Surface& surface, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::size_t nv = surface.vertices.size();
  std::vector<int> perm(nv);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  Surface out = surface;
  for (std::size_t i = 0; i < nv; ++i) {
    out.vertices[perm[i]] = surface.vertices[i];
    if (!surface.normals.empty()) out.normals[perm[i]] = surface.normals[i];
  }
  for (auto& t : out.triangles) {
    t = Eigen::Vector3i(perm[t[0]], perm[t[1]], perm[t[2]]);
    int r = static_cast<int>(rng() % 3);
    std::rotate(t.data(), t.data() + r, t.data() + 3);
  }
  std::shuffle(out.triangles.begin(), out.triangles.end(), rng);
  return out;
}

Surface decimated(const Surface& surface, double fraction) {
  open3d::geometry::TriangleMesh mesh;
  mesh.vertices_ = surface.vertices;
  mesh.triangles_ = surface.triangles;
  auto simple = mesh.SimplifyQuadricDecimation(
      static_cast<int>(fraction * static_cast<double>(surface.triangles.size())),
      std::numeric_limits<double>::infinity(), 1.0);
  simple->RemoveDegenerateTriangles();
  simple->RemoveUnreferencedVertices();
  Surface out;
  out.name = surface.name + " (decimated)";
  out.vertices = simple->vertices_;
  out.triangles = simple->triangles_;
  return out;
}

Surface with_noise(const Surface& surface, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, sigma);
  Surface out = surface;
  for (auto& v : out.vertices) v += Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
  return out;
}

std::string to_string(SavedPrecision precision) {
  switch (precision) {
    case SavedPrecision::Digits6:
      return "6 digits";
    case SavedPrecision::Digits7:
      return "7 digits";
    case SavedPrecision::Float32:
      return "float32";
  }
  return "?";
}

Surface resaved(const Surface& surface, SavedPrecision precision) {
  auto round = [precision](double x) {
    if (precision == SavedPrecision::Float32) return static_cast<double>(static_cast<float>(x));
    char text[32];
    std::snprintf(text, sizeof text, precision == SavedPrecision::Digits6 ? "%.6g" : "%.7g", x);
    return std::strtod(text, nullptr);
  };
  Surface out = surface;
  for (auto& v : out.vertices) v = v.unaryExpr(round);
  for (auto& n : out.normals) n = n.unaryExpr(round).normalized();
  return out;
}

Surface mapped(const Surface& surface, const Eigen::Matrix4d& t) {
  Surface out = transformed(surface, t);
  if (t.topLeftCorner<3, 3>().determinant() < 0)
    for (Eigen::Vector3i& f : out.triangles) std::swap(f[1], f[2]);
  return out;
}

Surface cropped(const Surface& surface, double area_fraction, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d axis = direction.normalized();
  std::vector<std::pair<double, int>> order;  // (height of the centroid, triangle)
  std::vector<double> area(surface.triangles.size());
  double total = 0;
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    const auto& f = surface.triangles[t];
    const Eigen::Vector3d &a = surface.vertices[f[0]], &b = surface.vertices[f[1]],
                          &c = surface.vertices[f[2]];
    area[t] = 0.5 * (b - a).cross(c - a).norm();
    total += area[t];
    order.emplace_back(axis.dot(a + b + c) / 3.0, static_cast<int>(t));
  }
  std::sort(order.begin(), order.end());
  Surface out;
  out.name = surface.name + " (cropped)";
  std::vector<int> index(surface.vertices.size(), -1);
  double kept = 0;
  for (const auto& [height, t] : order) {
    if (kept >= area_fraction * total) break;
    kept += area[t];
    Eigen::Vector3i face;
    for (int k = 0; k < 3; ++k) {
      int& v = index[surface.triangles[t][k]];
      if (v < 0) {
        v = static_cast<int>(out.vertices.size());
        out.vertices.push_back(surface.vertices[surface.triangles[t][k]]);
      }
      face[k] = v;
    }
    out.triangles.push_back(face);
  }
  return out;
}

Surface displaced_region(const Surface& mesh, int centre, double area_fraction, double amplitude,
                         std::vector<bool>* moved) {
  const std::size_t nv = mesh.vertices.size();
  std::vector<double> vertex_area(nv, 0.0);
  const std::vector<Eigen::Vector3d> normal = as_oriented_cloud(mesh).normals;
  double total = 0;
  for (const auto& f : mesh.triangles) {
    const double area = 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                                  .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]])
                                  .norm();
    for (int k = 0; k < 3; ++k) vertex_area[f[k]] += area / 3;
    total += area;
  }
  std::vector<int> order(nv);
  std::iota(order.begin(), order.end(), 0);
  const Eigen::Vector3d c = mesh.vertices[centre];
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return (mesh.vertices[a] - c).squaredNorm() < (mesh.vertices[b] - c).squaredNorm();
  });
  double covered = 0;
  std::size_t count = 0;
  while (count < nv && covered < area_fraction * total) covered += vertex_area[order[count++]];
  const double radius = (mesh.vertices[order[count - 1]] - c).norm();
  Surface out = mesh;
  if (moved) moved->assign(nv, false);
  for (std::size_t k = 0; k < count; ++k) {
    const int v = order[k];
    const double t = (mesh.vertices[v] - c).norm() / radius;
    out.vertices[v] += amplitude * 0.5 * (1 + std::cos(M_PI * t)) * normal[v];
    if (moved) (*moved)[v] = true;
  }
  return out;
}

double rotation_degrees(const Eigen::Matrix3d& r) {
  return std::acos(std::clamp((r.trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
}

double overlap_fraction(const std::vector<Eigen::Vector3d>& a,
                        const std::vector<Eigen::Vector3d>& b, double radius) {
  if (a.empty()) return 0.0;
  Eigen::MatrixXd points(3, static_cast<Eigen::Index>(b.size()));
  for (std::size_t i = 0; i < b.size(); ++i) points.col(static_cast<Eigen::Index>(i)) = b[i];
  const open3d::geometry::KDTreeFlann tree(points);
  const std::size_t near = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, a.size()), std::size_t{0},
      [&](const auto& range, std::size_t count) {
        std::vector<int> index;
        std::vector<double> distance2;
        for (std::size_t i = range.begin(); i != range.end(); ++i)
          if (tree.SearchKNN(a[i], 1, index, distance2) > 0 && distance2[0] <= radius * radius)
            ++count;
        return count;
      },
      std::plus<>());
  return static_cast<double>(near) / static_cast<double>(a.size());
}

double normal_agreement(const Surface& cloud, const std::vector<Eigen::Vector3d>& points,
                        const std::vector<Eigen::Vector3d>& normals) {
  Eigen::MatrixXd matrix(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i)
    matrix.col(static_cast<Eigen::Index>(i)) = points[i];
  const open3d::geometry::KDTreeFlann tree(matrix);
  std::size_t agree = 0;
  std::vector<int> index;
  std::vector<double> distance2;
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i)
    if (tree.SearchKNN(cloud.vertices[i], 1, index, distance2) > 0 &&
        cloud.normals[i].dot(normals[index[0]]) > 0)
      ++agree;
  return cloud.vertices.empty() ? 0.0 : static_cast<double>(agree) / cloud.vertices.size();
}

namespace {
PosedScan posed_scan(const std::filesystem::path& folder, const ScanPose& pose) {
  return {std::filesystem::path(pose.file).stem().string(),
          read_surface((folder / pose.file).string()), pose.to_world};
}
}  // namespace

std::vector<PosedScan> bunny_scans(const std::string& data_dir) {
  const std::filesystem::path folder = data_dir + "/bunny/scans/";
  std::vector<PosedScan> scans;
  for (const ScanPose& pose : read_scan_poses((folder / "bun.conf").string()))
    scans.push_back(posed_scan(folder, pose));
  return scans;
}

PosedScan bunny_scan(const std::string& conf, const std::string& name) {
  const std::filesystem::path folder = std::filesystem::path(conf).parent_path();
  for (const ScanPose& pose : read_scan_poses(conf))
    if (std::filesystem::path(pose.file).stem() == name) return posed_scan(folder, pose);
  throw std::runtime_error(conf + ": no scan " + name);
}

FingerprintParams bunny_scan_params() {
  ParameterRequest r;
  r.delta = 0.003;
  r.rho = 0.02;
  return resolve_parameters(r, 1.0);
}

struct SurfaceDistance::Scene {
  open3d::t::geometry::RaycastingScene scene;
};

SurfaceDistance::SurfaceDistance(const Surface& mesh) : scene_(std::make_unique<Scene>()) {
  using open3d::core::Tensor;
  std::vector<float> vertices;
  for (const Eigen::Vector3d& v : mesh.vertices)
    vertices.insert(vertices.end(), {float(v.x()), float(v.y()), float(v.z())});
  std::vector<std::uint32_t> triangles;
  for (const Eigen::Vector3i& f : mesh.triangles)
    triangles.insert(triangles.end(),
                     {std::uint32_t(f[0]), std::uint32_t(f[1]), std::uint32_t(f[2])});
  const auto nv = static_cast<std::int64_t>(mesh.vertices.size());
  const auto nt = static_cast<std::int64_t>(mesh.triangles.size());
  scene_->scene.AddTriangles(Tensor(vertices, {nv, 3}, open3d::core::Float32),
                             Tensor(triangles, {nt, 3}, open3d::core::UInt32));
}

SurfaceDistance::~SurfaceDistance() = default;

double SurfaceDistance::quantile(const std::vector<Eigen::Vector3d>& points, double q) const {
  std::vector<float> query;
  for (const Eigen::Vector3d& p : points)
    query.insert(query.end(), {float(p.x()), float(p.y()), float(p.z())});
  const auto n = static_cast<std::int64_t>(points.size());
  const open3d::core::Tensor d =
      scene_->scene.ComputeDistance(open3d::core::Tensor(query, {n, 3}, open3d::core::Float32), 1);
  std::vector<float> distances = d.ToFlatVector<float>();
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * double(distances.size() - 1));
  std::nth_element(distances.begin(), distances.begin() + k, distances.end());
  return distances[k];
}

std::vector<std::uint64_t> synthetic_keys(std::mt19937_64& rng, int m,
                                          const std::vector<std::uint64_t>* base, double shared,
                                          const std::vector<std::uint64_t>* common,
                                          double background) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::uint64_t> keys(m);
  for (int j = 0; j < m; ++j) {
    if (base && u(rng) < shared)
      keys[j] = (*base)[j];
    else if (common && u(rng) < background)
      keys[j] = (*common)[j];
    else
      keys[j] = rng();
  }
  return keys;
}

Fingerprint synthetic_fingerprint(const FingerprintParams& params, const std::string& name,
                                  const std::vector<std::uint64_t>& keys) {
  Fingerprint fp;
  fp.params = params;
  fp.name = name;
  fp.num_shingles = 1000;
  fp.num_distinct = 900;
  fp.area = 1;
  fp.entries.resize(keys.size());
  for (std::size_t j = 0; j < keys.size(); ++j) {
    fp.entries[j].hash = keys[j];
    fp.entries[j].multiplicity = 1;
    fp.entries[j].shingle = static_cast<std::uint32_t>(j);
    // Distinct points on a unit-diagonal segment, as a shape normalised to it would give.
    fp.entries[j].centre =
        Eigen::Vector3f(0.9f * static_cast<float>(j) / static_cast<float>(keys.size()), 0.2f, 0.3f);
    fp.entries[j].normal = Eigen::Vector3f(0, 0, 1);
  }
  return fp;
}

ScratchDir::ScratchDir(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a folder " + pattern);
  path_ = pattern;
}

ScratchDir::ScratchDir(ScratchDir&& other) noexcept : path_(std::move(other.path_)) {
  other.path_.clear();
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

CliRun run_cli(const std::string& executable, const std::string& args) {
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() /
      ("shapeprint_cli_stderr_" + std::to_string(getpid()) + ".txt");
  const std::string command = executable + " " + args + " 2>" + err_file.string();
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  std::string err = file_bytes(err_file.string());
  std::error_code ignored;
  std::filesystem::remove(err_file, ignored);  // one per test process, left behind otherwise
  return {WEXITSTATUS(status), out, err};
}

namespace {

/// Whether `p` is inside the closed `mesh`: the parity of a ray's crossings (Moller-Trumbore).
bool inside(const Surface& mesh, const Eigen::Vector3d& p) {
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5773, 0.6121, 0.5407).normalized();
  int crossings = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]], e1 = mesh.vertices[t[1]] - a,
                          e2 = mesh.vertices[t[2]] - a;
    const Eigen::Vector3d q = dir.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-14) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(q) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d r = s.cross(e1);
    const double v = dir.dot(r) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(r) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

/// The triangles `keep` of `mesh` plus `extra` (vertices, triangles), with vertices renumbered.
Surface piece(const Surface& mesh, const std::vector<bool>& keep,
              const std::vector<Eigen::Vector3d>& extra_vertices,
              const std::vector<Eigen::Vector3i>& extra_triangles) {
  Surface out;
  out.name = mesh.name;
  std::vector<int> index(mesh.vertices.size(), -1);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (!keep[f]) continue;
    Eigen::Vector3i t;
    for (int k = 0; k < 3; ++k) {
      int& slot = index[mesh.triangles[f][k]];
      if (slot < 0)
        slot = static_cast<int>(out.vertices.size()),
        out.vertices.push_back(mesh.vertices[mesh.triangles[f][k]]);
      t[k] = slot;
    }
    out.triangles.push_back(t);
  }
  std::vector<int> extra_index(extra_vertices.size(), -1);
  for (const Eigen::Vector3i& e : extra_triangles) {
    Eigen::Vector3i t;
    for (int k = 0; k < 3; ++k) {
      int& slot = extra_index[e[k]];
      if (slot < 0)
        slot = static_cast<int>(out.vertices.size()), out.vertices.push_back(extra_vertices[e[k]]);
      t[k] = slot;
    }
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace

Fracture fractured(const Surface& mesh, double roughness) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) c += v;
  c /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& v : mesh.vertices) scatter += (v - c) * (v - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(scatter);
  const Eigen::Vector3d n = pca.eigenvectors().col(2), e1 = pca.eigenvectors().col(1),
                        e2 = n.cross(e1);
  const double d = bounding_box_diagonal(mesh), amplitude = roughness * d;
  auto height = [&](double u, double v) {
    return amplitude *
           (std::sin(2 * M_PI * u / (0.23 * d)) + std::sin(2 * M_PI * v / (0.31 * d) + 1) +
            0.5 * std::sin(2 * M_PI * (u + v) / (0.17 * d) + 2)) /
           2.5;
  };
  // The fracture face: the height field on a grid, cells whose corners all lie inside the mesh.
  const int cells = 120;
  const double step = d / cells;
  std::vector<Eigen::Vector3d> grid;
  std::vector<char> in;
  for (int i = 0; i <= cells; ++i)
    for (int j = 0; j <= cells; ++j) {
      const double u = (i - cells / 2) * step, v = (j - cells / 2) * step;
      grid.push_back(c + u * e1 + v * e2 + height(u, v) * n);
      in.push_back(inside(mesh, grid.back()));
    }
  auto at = [&](int i, int j) { return i * (cells + 1) + j; };
  std::vector<Eigen::Vector3i> up, down;  // face normal +n (B's) and -n (A's)
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      const int q00 = at(i, j), q10 = at(i + 1, j), q11 = at(i + 1, j + 1), q01 = at(i, j + 1);
      if (!(in[q00] && in[q10] && in[q11] && in[q01])) continue;
      up.push_back({q00, q10, q11}), up.push_back({q00, q11, q01});
      down.push_back({q00, q11, q10}), down.push_back({q00, q01, q11});
    }
  std::vector<bool> above(mesh.triangles.size()), below(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3d x =
        (mesh.vertices[mesh.triangles[f][0]] + mesh.vertices[mesh.triangles[f][1]] +
         mesh.vertices[mesh.triangles[f][2]]) /
            3 -
        c;
    above[f] = n.dot(x) > height(e1.dot(x), e2.dot(x));
    below[f] = !above[f];
  }
  return {piece(mesh, above, grid, down), piece(mesh, below, grid, up)};
}

}  // namespace shapeprint::fixtures
