#include <gtest/gtest.h>
#include <open3d/geometry/KDTreeFlann.h>

#include <algorithm>
#include <cmath>

#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/sampling/sample_surface.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

struct SpacingStats {
  double min_nn, median_nn;          // distances between samples
  double coverage_99, coverage_max;  // distance from surface points to the nearest sample
};

SpacingStats spacing_stats(const std::vector<SurfacePoint>& samples,
                           const SurfaceMeasure& measure) {
  Eigen::MatrixXd pts(3, samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) pts.col(i) = samples[i].position;
  open3d::geometry::KDTreeFlann tree(pts);
  std::vector<int> idx;
  std::vector<double> d2;
  std::vector<double> nn;
  for (const auto& s : samples) {
    tree.SearchKNN(s.position, 2, idx, d2);
    nn.push_back(std::sqrt(d2[1]));
  }
  std::vector<double> cover;
  for (std::size_t i = 0; i < measure.points.size(); i += 7) {
    tree.SearchKNN(measure.points[i], 1, idx, d2);
    cover.push_back(std::sqrt(d2[0]));
  }
  std::sort(nn.begin(), nn.end());
  std::sort(cover.begin(), cover.end());
  return {nn.front(), nn[nn.size() / 2], cover[cover.size() * 99 / 100], cover.back()};
}

struct Bunny : ::testing::Test {
  void SetUp() override {
    auto path = fixtures::data_file("bunny/reconstruction/bun_zipper.ply");
    if (!path) {
      if (fixtures::running_in_ci()) FAIL() << "shared data missing (set SHAPEPRINT_DATA)";
      GTEST_SKIP() << "shared data missing";
    }
    mesh = read_surface(*path);
    delta = 0.01 * bounding_box_diagonal(mesh);
    SurfaceMeasureOptions mo;
    mo.spacing = delta / 4;
    measure = build_surface_measure(mesh, mo);
  }
  Surface mesh;
  double delta = 0;
  SurfaceMeasure measure;
};

}  // namespace

TEST_F(Bunny, SampleCountMatchesAreaOverPiDeltaSquared) {
  SamplingOptions o;
  o.delta = delta;
  auto samples = sample_surface(mesh, measure, o);
  const double n = static_cast<double>(sample_count(measure.area, delta));
  EXPECT_NEAR(static_cast<double>(samples.size()), n, 4 * std::sqrt(n));
  EXPECT_NEAR(measure.area, mesh_area(mesh), 1e-9 * mesh_area(mesh));
}

TEST_F(Bunny, RepulsionSpreadsSamplesAndCoversTheSurface) {
  SamplingOptions random_only;
  random_only.delta = delta;
  random_only.method = Sampler::Repulsion;
  random_only.repulsion_iterations = 0;
  SamplingOptions relaxed = random_only;
  relaxed.repulsion_iterations = 20;
  SpacingStats before = spacing_stats(sample_surface(mesh, measure, random_only), measure);
  SpacingStats after = spacing_stats(sample_surface(mesh, measure, relaxed), measure);
  // n = A / (pi delta^2) on a hexagonal packing would put neighbours ~1.9 delta apart with a
  // covering radius of ~1.1 delta; random placement has near-coincident pairs and big holes.
  EXPECT_LT(before.min_nn, 0.1 * delta);
  EXPECT_GT(after.min_nn, 0.9 * delta);
  EXPECT_GT(after.median_nn, 1.5 * delta);
  EXPECT_LT(after.coverage_99, 1.7 * delta);
  EXPECT_LT(after.coverage_max, 3.0 * delta);
  EXPECT_LT(after.coverage_99, before.coverage_99);
}

TEST_F(Bunny, SamplesAreDeterministicAndIndependentOfOrderAndPose) {
  SamplingOptions o;
  o.delta = delta;
  auto a = sample_surface(mesh, measure, o);
  auto again = sample_surface(mesh, measure, o);
  ASSERT_EQ(a.size(), again.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].position, again[i].position);

  const Eigen::Isometry3d motion = fixtures::random_rigid_motion(3, 1.0);
  Surface moved = fixtures::shuffled(transformed(mesh, motion.matrix()), 4);
  SurfaceMeasureOptions mo;
  mo.spacing = delta / 4;
  SurfaceMeasure moved_measure = build_surface_measure(moved, mo);
  auto b = sample_surface(moved, moved_measure, o);
  ASSERT_EQ(a.size(), b.size());
  // Exactly the same draws; float rounding of the moved copy only perturbs the relaxation.
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    same += (motion * a[i].position - b[i].position).norm() < 1e-3 * delta;
  EXPECT_GT(static_cast<double>(same) / a.size(), 0.99);

  auto other_seed = sample_surface(mesh, measure, o, 2);
  EXPECT_NE(other_seed.front().position, a.front().position);
}

TEST_F(Bunny, PoissonDiskAlternativeAlsoSpreadsSamples) {
  SamplingOptions o;
  o.delta = delta;
  o.method = Sampler::PoissonDisk;
  auto samples = sample_surface(mesh, measure, o);
  EXPECT_EQ(samples.size(), sample_count(measure.area, delta));
  SpacingStats s = spacing_stats(samples, measure);
  EXPECT_GT(s.min_nn, 0.5 * delta);
  EXPECT_LT(s.coverage_99, 2.0 * delta);
  for (const auto& p : samples) ASSERT_GE(p.node, 0);
}

TEST_F(Bunny, HardCoreSamplesKeepTheirDistanceAndSurviveResaving) {
  SamplingOptions o;
  o.delta = delta;
  o.method = Sampler::HardCore;
  const std::vector<SurfacePoint> samples = sample_surface(mesh, measure, o);
  // The count is sample_count() in expectation (within a few percent of it).
  const double n = static_cast<double>(sample_count(measure.area, delta));
  EXPECT_NEAR(static_cast<double>(samples.size()), n, 0.05 * n);
  // Hard core: no two samples closer than its radius (0.97 delta at oversampling 3); random
  // placement alone leaves near-coincident pairs.
  const SpacingStats s = spacing_stats(samples, measure);
  EXPECT_GT(s.min_nn, 0.95 * delta);
  EXPECT_LT(s.coverage_99, 2.0 * delta);

  // A moved copy saved with 7 significant digits: most samples are the same points (with 20
  // repulsion steps, 1536 of 2462 on bun_zipper_res2 kept their place within 1e-5 of the
  // diagonal at the fragile delta; docs/accuracy.md).
  const Eigen::Isometry3d motion = fixtures::random_rigid_motion(5, bounding_box_diagonal(mesh));
  const Surface copy =
      fixtures::resaved(transformed(mesh, motion.matrix()), fixtures::SavedPrecision::Digits7);
  SurfaceMeasureOptions mo;
  mo.spacing = delta / 4;
  const std::vector<SurfacePoint> moved = sample_surface(copy, build_surface_measure(copy, mo), o);
  Eigen::MatrixXd pts(3, moved.size());
  for (std::size_t i = 0; i < moved.size(); ++i) pts.col(i) = moved[i].position;
  const open3d::geometry::KDTreeFlann tree(pts);
  std::vector<int> idx;
  std::vector<double> d2;
  std::size_t same = 0;
  for (const SurfacePoint& p : samples) {
    tree.SearchKNN(motion * p.position, 1, idx, d2);
    same += std::sqrt(d2[0]) < 1e-3 * delta;
  }
  RecordProperty("same_after_resaving", std::to_string(static_cast<double>(same) / n));
  EXPECT_GT(static_cast<double>(same) / samples.size(), 0.95);  // measured 0.975
}

TEST(Sampling, RangeScanSamplesLieOnTheCloud) {
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/scans/bun045.ply");
  Surface scan = read_surface(path);
  const double delta = 0.003;
  SamplingOptions o;
  o.delta = delta;
  o.method = Sampler::Repulsion;  // the scan presets' sampler
  SurfaceMeasureOptions mo;
  mo.spacing = delta / 4;
  // As compute_signatures builds the measure for this sampler.
  SurfaceMeasure measure = build_surface_measure(scan, mo, anchor_rule(o));
  auto samples = sample_surface(scan, measure, o);
  const double n = static_cast<double>(sample_count(measure.area, delta));
  EXPECT_NEAR(static_cast<double>(samples.size()), n, 0.1 * n);
  SpacingStats s = spacing_stats(samples, measure);
  EXPECT_GT(s.min_nn, 0.9 * delta);
  EXPECT_GT(s.median_nn, 1.5 * delta);
  EXPECT_LT(s.coverage_99, 1.7 * delta);
  // On the cloud: most samples within a fifth of delta of a scanned point (the scan's points are
  // about 0.7 mm apart), none far. Measured: 82.6 % within 0.2 delta, 97.0 % within delta, all
  // within 4 delta (docs/accuracy.md, "Samples on a range scan").
  std::vector<Eigen::Vector3d> positions, normals;
  for (const SurfacePoint& p : samples)
    positions.push_back(p.position), normals.push_back(p.normal);
  EXPECT_GT(fixtures::overlap_fraction(positions, scan.vertices, 0.2 * delta), 0.8);
  EXPECT_GT(fixtures::overlap_fraction(positions, scan.vertices, delta), 0.95);
  EXPECT_EQ(fixtures::overlap_fraction(positions, scan.vertices, 4 * delta), 1.0);
  Surface as_cloud;
  as_cloud.vertices = positions, as_cloud.normals = normals;
  EXPECT_GT(fixtures::normal_agreement(as_cloud, scan.vertices, scan.normals), 0.99);
  EXPECT_THROW(
      {
        o.method = Sampler::PoissonDisk;
        sample_surface(scan, measure, o);
      },
      std::invalid_argument);
}
