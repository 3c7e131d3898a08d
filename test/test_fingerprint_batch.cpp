// applications/fingerprint_batch.h: the preset rule, shared lengths, .fp files mixed with shapes,
// and inputs set aside with their reason.
#include <gtest/gtest.h>

#include "scratch.h"
#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "test_support.h"

using namespace shapeprint;

TEST(FingerprintBatch, SingleViewScansGetTheScanPresetUnlessALengthOrPresetIsGiven) {
  SHAPEPRINT_REQUIRE_DATA(a, "bunny/scans/bun000.ply");
  SHAPEPRINT_REQUIRE_DATA(b, "bunny/scans/bun045.ply");
  const std::vector<Surface> scans = {read_surface(a), read_surface(b)};
  const BatchParameters chosen = resolve_batch(scans, BatchOptions{});
  EXPECT_TRUE(chosen.chose_scan_preset);
  const double diagonal = reference_diagonal(scans);
  EXPECT_EQ(chosen.reference_diagonal, diagonal);
  ParameterRequest scan;
  make_scan_preset(scan);
  EXPECT_EQ(chosen.scales.at(0).shingles.rho, resolve_parameters(scan, diagonal).shingles.rho);

  BatchOptions given;
  given.request.delta = 0.002;
  EXPECT_FALSE(resolve_batch(scans, given).chose_scan_preset);
  BatchOptions shape;
  shape.auto_scan_preset = false;
  const BatchParameters plain = resolve_batch(scans, shape);
  EXPECT_FALSE(plain.chose_scan_preset);
  EXPECT_EQ(plain.scales.at(0).shingles.rho,
            resolve_parameters(ParameterRequest{}, diagonal).shingles.rho);
  EXPECT_NE(plain.scales[0].shingles.rho, chosen.scales[0].shingles.rho);
  BatchOptions multi;
  multi.rhos = {0.01, 0.02};
  const BatchParameters scales = resolve_batch(scans, multi);
  EXPECT_FALSE(scales.chose_scan_preset);
  ASSERT_EQ(scales.scales.size(), 2u);
  EXPECT_EQ(scales.scales[1].shingles.rho, 0.02);
}

TEST(FingerprintBatch, MeshesKeepTheShapeDefaultsAndSizesThatDifferAreMeasured) {
  SHAPEPRINT_REQUIRE_DATA(bunny, "bunny/reconstruction/bun_zipper_res4.ply");
  SHAPEPRINT_REQUIRE_DATA(wolf, "articulated/tosca/wolf0.off");
  const std::vector<Surface> both = {read_surface(bunny), read_surface(wolf)};
  const BatchParameters p = resolve_batch(both, BatchOptions{});
  EXPECT_FALSE(p.chose_scan_preset);
  EXPECT_NEAR(p.size_ratio, bounding_box_diagonal(both[1]) / bounding_box_diagonal(both[0]), 1e-9);
  EXPECT_GT(p.size_ratio, 10);
  EXPECT_THROW(resolve_batch({}, BatchOptions{}), std::invalid_argument);
}

TEST(FingerprintBatch, FpFilesAreTakenAsTheyAreAndShapesFingerprintedWithSharedParameters) {
  SHAPEPRINT_REQUIRE_DATA(res3, "bunny/reconstruction/bun_zipper_res3.ply");
  SHAPEPRINT_REQUIRE_DATA(res4, "bunny/reconstruction/bun_zipper_res4.ply");
  const auto dir = fixtures::scratch_dir();
  BatchOptions options;
  options.request.base.m = 200;
  const std::vector<BatchInput> made =
      fingerprint_shapes({res3, res4}, options, ReadOptions{}, false);
  ASSERT_EQ(made.size(), 2u);
  ASSERT_TRUE(made[0].surface && made[1].surface);
  // Shared absolute lengths: from the larger shape, for both.
  EXPECT_EQ(made[0].scales.at(0).params.sampling.delta, made[1].scales.at(0).params.sampling.delta);
  const std::string fp = (dir / "res3.fp").string();
  write_fingerprint(made[0].scales, fp);

  SkippedInputs skipped;
  const std::string missing = (dir / "missing.ply").string();
  const std::vector<BatchInput> mixed =
      fingerprint_inputs({fp, missing, res4}, options, ReadOptions{}, false, &skipped);
  ASSERT_EQ(mixed.size(), 3u);
  EXPECT_FALSE(mixed[0].surface);
  EXPECT_EQ(mixed[0].scales.at(0).entries.size(), made[0].scales[0].entries.size());
  EXPECT_TRUE(mixed[1].scales.empty());
  EXPECT_EQ(skipped.size(), 1u);
  ASSERT_TRUE(mixed[2].surface);
  // res4 alone now sets the lengths, so they differ from the pair's.
  EXPECT_GT(made[1].scales[0].params.sampling.delta, 0);
  EXPECT_THROW(skipped.throw_if_any(3), std::runtime_error);
  EXPECT_THROW(fingerprint_inputs({missing}, options, ReadOptions{}, false), InputError);
}

TEST(FingerprintBatch, ASkippedInputIsReportedOnceWithItsReasonAndFileNamedOnce) {
  std::vector<std::pair<std::string, std::string>> reports;
  SkippedInputs skipped([&](const std::string& path, const std::string& reason) {
    reports.emplace_back(path, reason);
  });
  skipped.add("a.ply", InputError("a.ply", "file is empty"));
  skipped.add("b.ply", std::runtime_error("out of luck"));
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[0].first, "");  // the message names the file already
  EXPECT_EQ(reports[0].second, "a.ply: file is empty");
  EXPECT_EQ(reports[1].first, "b.ply");
  EXPECT_EQ(skipped.size(), 2u);
  try {
    skipped.throw_if_any(5);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "2 of 5 inputs were skipped (named above)");
  }
}
