// Helpers shared by the tests and benchmarks: the shared data folder and shape perturbations.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint::fixtures {

/// $SHAPEPRINT_DATA, else the ../shared/data folder next to the source tree. Empty if missing.
std::string data_dir();

/// Full path of `relative` inside data_dir(), or nullopt when the data folder is missing.
std::optional<std::string> data_file(const std::string& relative);

/// True when running under CI (CI=true): tests needing data must fail, not skip, without it.
bool running_in_ci();

/// A random rotation (uniform quaternion) and a translation of up to `translation` in each axis.
Eigen::Isometry3d random_rigid_motion(std::uint64_t seed, double translation);

/// The same surface with vertices and faces randomly permuted and each face's corners rotated.
Surface shuffled(const Surface& surface, std::uint64_t seed);

/// Quadric decimation to about `fraction` of the triangles (Open3D).
Surface decimated(const Surface& surface, double fraction);

/// Vertices displaced along a random direction by N(0, sigma^2) per coordinate.
Surface with_noise(const Surface& surface, double sigma, std::uint64_t seed);

/// How a file writer stores coordinates: as text with this many significant digits (printf's
/// %.Ng) or as float32 binary.
enum class SavedPrecision { Digits6, Digits7, Float32 };
std::string to_string(SavedPrecision precision);
/// The surface as it reads back after being saved at `precision` (each coordinate rounded).
Surface resaved(const Surface& surface, SavedPrecision precision);

/// `surface` under the linear map and shift `t` (a similarity, or a mirror); an improper map turns
/// the triangles inside out, so a mirror image (as modelling programs make one) also reverses
/// them to keep them facing out.
Surface mapped(const Surface& surface, const Eigen::Matrix4d& t);

/// The part of a mesh on one side of a plane (normal `direction`), placed so that it keeps about
/// `area_fraction` of the area (whole triangles, chosen by their centroids).
Surface cropped(const Surface& surface, double area_fraction, const Eigen::Vector3d& direction);

/// A local edit: the vertices nearest to vertex `centre` that carry about `area_fraction` of the
/// area, pushed along their normals by a smooth bump of height `amplitude` (zero at the rim).
/// `moved` (if given) flags the displaced vertices.
Surface displaced_region(const Surface& mesh, int centre, double area_fraction, double amplitude,
                         std::vector<bool>* moved = nullptr);

/// Angle of the rotation `r`, in degrees: the error of an estimated rotation when r = truth^T est.
double rotation_degrees(const Eigen::Matrix3d& r);

/// Fraction of the points `a` that have a point of `b` within `radius` (both in one frame).
double overlap_fraction(const std::vector<Eigen::Vector3d>& a,
                        const std::vector<Eigen::Vector3d>& b, double radius);

/// Fraction of the cloud's normals within 90 degrees of the normal at the nearest of `points`.
double normal_agreement(const Surface& cloud, const std::vector<Eigen::Vector3d>& points,
                        const std::vector<Eigen::Vector3d>& normals);

/// A closed mesh broken in two along a rough surface: a height field of sines (amplitude
/// `roughness` times the diagonal) across the middle of the longest axis. Each fragment is its
/// part of the shell plus the fracture face (the height field where it lies inside the mesh),
/// facing out of the fragment: B's face is A's with the opposite orientation. Both stay in the
/// mesh's frame and are left open where face and shell meet (they are not stitched).
struct Fracture {
  Surface a, b;
};
Fracture fractured(const Surface& closed_mesh, double roughness);

/// Min-hash keys of a made-up fingerprint of length m: component j is (*base)[j] with
/// probability `shared` when `base` is given, else (*common)[j] with probability `background`
/// when `common` is given, else a random key. (The draws per component are in that order, so a
/// caller's stream of collections repeats.)
std::vector<std::uint64_t> synthetic_keys(std::mt19937_64& rng, int m,
                                          const std::vector<std::uint64_t>* base, double shared,
                                          const std::vector<std::uint64_t>* common = nullptr,
                                          double background = 0);

/// A fingerprint under `params` whose min-hash keys are `keys` (first occurrences), with made-up
/// but distinct shingle locations within a unit diagonal: what the stores and indexes see of a
/// real one, normalised.
Fingerprint synthetic_fingerprint(const FingerprintParams& params, const std::string& name,
                                  const std::vector<std::uint64_t>& keys);

/// A fresh, empty folder under the system's temporary directory, unique to this object even when
/// several test runs share the machine (mkdtemp), removed with its contents on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix = "shapeprint");
  ~ScratchDir();
  ScratchDir(ScratchDir&& other) noexcept;
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ScratchDir& operator=(ScratchDir&&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Distances from points to a triangle mesh's surface (Open3D's RaycastingScene), e.g. to say
/// whether an aligned scan lies on the object it was made from.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const Surface& mesh);
  ~SurfaceDistance();
  SurfaceDistance(const SurfaceDistance&) = delete;
  SurfaceDistance& operator=(const SurfaceDistance&) = delete;
  /// The `q`-quantile (in [0, 1]) of the distances of `points` (not empty) to the surface.
  double quantile(const std::vector<Eigen::Vector3d>& points, double q) const;

 private:
  struct Scene;
  std::unique_ptr<Scene> scene_;
};

/// What a command printed and how it exited.
struct CliRun {
  int status;            ///< exit code
  std::string out, err;  ///< stdout and stderr
};
/// The bytes of the file at `path` (empty when it cannot be read).
std::string file_bytes(const std::string& path);

/// Runs `executable args` through the shell (so `args` may quote) and captures both streams.
CliRun run_cli(const std::string& executable, const std::string& args);

/// The Stanford bunny range scans with their ground-truth poses (bun.conf), in .conf order.
struct PosedScan {
  std::string name;
  Surface scan;                ///< in its own scanner frame, as read
  Eigen::Isometry3d to_world;  ///< into the frame of bun_zipper.ply
};
std::vector<PosedScan> bunny_scans(const std::string& data_dir);
/// The one scan `name` (say "bun000") of the .conf file `conf`: reading all ten takes long.
PosedScan bunny_scan(const std::string& conf, const std::string& name);
/// Fingerprint parameters for the bunny scans: delta 0.003, rho 0.02 (absolute).
FingerprintParams bunny_scan_params();

}  // namespace shapeprint::fixtures

/// Inside a TEST: resolves `var` to the data file or skips (fails under CI) when data is missing.
#define SHAPEPRINT_REQUIRE_DATA(var, relative)                                     \
  std::string var;                                                                 \
  {                                                                                \
    auto found_ = ::shapeprint::fixtures::data_file(relative);                     \
    if (!found_) {                                                                 \
      if (::shapeprint::fixtures::running_in_ci())                                 \
        FAIL() << "shared data missing (set SHAPEPRINT_DATA): " << (relative);     \
      GTEST_SKIP() << "shared data missing (set SHAPEPRINT_DATA): " << (relative); \
    }                                                                              \
    var = *found_;                                                                 \
  }
