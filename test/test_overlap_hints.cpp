#include <gtest/gtest.h>

#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "test_support.h"

using namespace shapeprint;

TEST(OverlapHints, MatchedShinglesOfOverlappingScansCorrespondFarAboveChance) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  const auto a = fixtures::bunny_scan(conf, "bun000"), b = fixtures::bunny_scan(conf, "bun045");
  const FingerprintParams p = fixtures::bunny_scan_params();
  const OverlapHints hints =
      overlap_hints(fingerprint_surface(a.scan, p), fingerprint_surface(b.scan, p));
  ASSERT_GT(hints.matches.size(), 50u);
  // In the true common frame, the two centres of a matched pair lie within rho of each other far
  // more often than the centres of unrelated pairs (the same centres, paired off by a shift).
  const std::size_t n = hints.matches.size();
  auto share_close = [&](std::size_t shift) {
    std::size_t close = 0;
    for (std::size_t i = 0; i < n; ++i)
      close += (a.to_world * hints.matches[i].centre_a.cast<double>() -
                b.to_world * hints.matches[(i + shift) % n].centre_b.cast<double>())
                   .norm() < p.shingles.rho;
    return static_cast<double>(close) / n;
  };
  const double matched = share_close(0);
  double chance = 0;
  for (std::size_t shift = 1; shift <= 20; ++shift) chance += share_close(shift * n / 21) / 20;
  RecordProperty("matched_within_rho", std::to_string(matched));
  RecordProperty("chance_within_rho", std::to_string(chance));
  EXPECT_GT(matched, 3 * chance) << "matched " << matched << ", chance " << chance;

  // The geometrically consistent ones are nearly all true correspondences.
  const std::vector<MatchedShingle> kept = consistent_matches(hints.matches, p.shingles.rho / 2);
  std::size_t kept_close = 0;
  for (const MatchedShingle& m : kept)
    kept_close +=
        (a.to_world * m.centre_a.cast<double>() - b.to_world * m.centre_b.cast<double>()).norm() <
        p.shingles.rho;
  RecordProperty("consistent", std::to_string(kept.size()));
  RecordProperty("consistent_within_rho", std::to_string(double(kept_close) / kept.size()));
  EXPECT_GE(kept.size(), 10u);
  EXPECT_GT(static_cast<double>(kept_close) / kept.size(), 0.9);
}
