#include "test_support.h"

#include <open3d/geometry/TriangleMesh.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <random>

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

Surface transformed(const Surface& surface, const Eigen::Isometry3d& motion) {
  Surface out = surface;
  for (auto& v : out.vertices) v = motion * v;
  for (auto& n : out.normals) n = motion.linear() * n;
  return out;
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

}  // namespace shapeprint::fixtures
