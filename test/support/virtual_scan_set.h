// Ten virtual scans of a mesh with their ground-truth poses: the scan-alignment test case that
// any mesh becomes (GoogleTest only: its checks are EXPECTs).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "scratch.h"
#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"
#include "virtual_scanner.h"

namespace shapeprint::fixtures {

/// Ten virtual scans of a mesh (the scanner's default settings unless `scanner` says otherwise),
/// each read back from a file as a user's scans would be, with their fingerprints at `align`'s
/// parameters and their ground-truth poses.
struct VirtualSet {
  Surface mesh;
  std::vector<Surface> scans;
  std::vector<Eigen::Isometry3d> truth;
  std::vector<Fingerprint> fingerprints;
  AlignmentOptions options;

  explicit VirtualSet(const std::string& path, const VirtualScannerOptions& scanner = {})
      : mesh(read_surface(path)) {
    const std::filesystem::path dir = scratch_dir();
    std::filesystem::create_directories(dir);
    ReadOptions scanner_at_origin;
    scanner_at_origin.viewpoint = Eigen::Vector3d::Zero();
    for (const auto& v : virtual_scans(mesh, scanner)) {
      const std::string file = (dir / (v.name + ".ply")).string();
      write_surface(v.scan, file);
      scans.push_back(read_surface(file, scanner_at_origin));
      truth.push_back(v.to_world);
    }
    std::filesystem::remove_all(dir);
    const double reference = reference_diagonal(scans);
    ParameterRequest request;
    make_alignment_preset(request);
    const FingerprintParams p = resolve_parameters(request, reference);
    for (const Surface& x : scans) fingerprints.push_back(fingerprint_surface(x, p));
    options.registration.voxel_size = 0.01 * reference;
  }

  /// The scans aligned with `options`.
  ScanAlignment align() const { return align_scans(scans, fingerprints, options); }

  /// `a` joins every scan in one component, each pose within 2 degrees and 1 % of the mesh's
  /// diagonal of the truth.
  void expect_joined_in_true_poses(const ScanAlignment& a) const {
    ASSERT_EQ(a.components.size(), 1u);
    const double diagonal = bounding_box_diagonal(mesh);
    for (std::size_t i = 1; i < scans.size(); ++i) {
      const Eigen::Matrix4d est = a.to_common[i];
      const Eigen::Matrix4d want = (truth[0].inverse() * truth[i]).matrix();
      EXPECT_LT(
          rotation_degrees(want.topLeftCorner<3, 3>().transpose() * est.topLeftCorner<3, 3>()), 2.0)
          << i;
      EXPECT_LT((est.topRightCorner<3, 1>() - want.topRightCorner<3, 1>()).norm(), 0.01 * diagonal)
          << i;
    }
  }

  /// The largest rotation error of a scan's pose relative to the first scan of its component.
  double worst_rotation_degrees(const ScanAlignment& a) const {
    double worst = 0;
    for (const auto& c : a.components)
      for (int i : c)
        worst =
            std::max(worst, rotation_degrees(a.to_common[i].topLeftCorner<3, 3>().transpose() *
                                             (truth[c.front()].inverse() * truth[i]).rotation()));
    return worst;
  }

  /// The largest distance, in diagonals of the mesh, between a scan's centroid carried into the
  /// mesh's frame through its component's first scan and where its true pose puts it.
  double worst_shift(const ScanAlignment& a) const {
    double worst = 0;
    for (const auto& c : a.components)
      for (int i : c) {
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& p : scans[i].vertices) centre += p;
        centre /= static_cast<double>(scans[i].vertices.size());
        const Eigen::Vector3d found =
            truth[c.front()] * (a.to_common[i] * centre.homogeneous()).head<3>();
        worst = std::max(worst, (found - truth[i] * centre).norm());
      }
    return worst / bounding_box_diagonal(mesh);
  }
};

}  // namespace shapeprint::fixtures
