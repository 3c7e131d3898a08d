// The compact form a store keeps: 16-bit mixed keys and quantised shingle locations. Its
// estimates and verified overlaps must be those of the whole fingerprint, on real scans.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/util/error.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

std::vector<MinHashEntry> random_entries(std::size_t m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> gauss;
  std::uniform_real_distribution<float> uniform(-3, 5);
  std::vector<MinHashEntry> out(m);
  for (MinHashEntry& e : out) {
    e.centre = {uniform(rng), 0.1f * uniform(rng), uniform(rng)};
    e.normal = Eigen::Vector3f(gauss(rng), gauss(rng), gauss(rng)).normalized();
  }
  return out;
}

double angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

}  // namespace

TEST(CompactFingerprint, LocationsComeBackWithinTheirQuantisation) {
  const std::vector<MinHashEntry> entries = random_entries(5000, 3);
  const std::string bytes = encode_locations(entries);
  ASSERT_EQ(bytes.size(), compact_locations_size(entries.size()));
  std::vector<MinHashEntry> back(entries.size());
  decode_locations(bytes, back, "test");
  Eigen::Vector3f lo = entries[0].centre, hi = lo;
  for (const MinHashEntry& e : entries) lo = lo.cwiseMin(e.centre), hi = hi.cwiseMax(e.centre);
  double worst_angle = 0;
  for (std::size_t j = 0; j < entries.size(); ++j) {
    for (int k = 0; k < 3; ++k)
      EXPECT_LE(std::abs(back[j].centre[k] - entries[j].centre[k]),
                (hi[k] - lo[k]) / 131070.0 + 1e-6)
          << "entry " << j << " axis " << k;
    EXPECT_NEAR(back[j].normal.norm(), 1.0, 1e-6);
    worst_angle = std::max(worst_angle, angle_deg(back[j].normal, entries[j].normal));
  }
  EXPECT_LT(worst_angle, 0.06);  // every octant of the sphere was drawn
  EXPECT_THROW(decode_locations(bytes.substr(1), back, "test"), InputError);
}

TEST(CompactFingerprint, EntriesOfOneShingleShareTheirIndexOthersDoNot) {
  std::vector<MinHashEntry> entries = random_entries(6, 5);
  entries[4] = entries[1];  // the same shingle won two permutations
  std::vector<MinHashEntry> back(entries.size());
  decode_locations(encode_locations(entries), back, "test");
  EXPECT_EQ(back[4].shingle, back[1].shingle);
  for (std::size_t j : {0, 2, 3, 5}) EXPECT_NE(back[j].shingle, back[1].shingle);
}

TEST(CompactFingerprint, KeysAreMixedBeforeTheirLowBitsAreKept) {
  // Rabin hashes are linear, so raw low bits of similar signatures are correlated; the mixed
  // key of k and k + 65536 (equal low 16 bits) must differ almost always.
  int same = 0;
  for (std::uint64_t k = 1; k <= 1000; ++k) same += compact_key(k) == compact_key(k + 65536);
  EXPECT_LE(same, 2);
  for (std::uint64_t k = 1; k <= 1000; ++k)
    EXPECT_LT(compact_key(k * 0x9e3779b97f4a7c15ULL), 65536u);
}

TEST(CompactFingerprint, RealScansKeepTheirEstimateAndTheirVerifiedMotion) {
  SHAPEPRINT_REQUIRE_DATA(data, "bunny/scans/bun.conf");
  SHAPEPRINT_REQUIRE_DATA(other, "retrieval/shrec07_watertight/teddy_162.off");
  const auto scans = fixtures::bunny_scans(fixtures::data_dir());
  const Surface full = read_surface(fixtures::data_dir() + "/bunny/reconstruction/bun_zipper.ply");
  const double diagonal = bounding_box_diagonal(full);
  ParameterRequest r;
  r.delta = 0.011 * diagonal;
  r.rho = 0.075 * diagonal;
  const FingerprintParams p = resolve_parameters(r, diagonal);
  std::vector<Fingerprint> whole;
  for (const auto& s : scans)
    if (s.name == "bun000" || s.name == "bun045") whole.push_back(fingerprint_surface(s.scan, p));
  Surface teddy = read_surface(other);
  const double scale = diagonal / bounding_box_diagonal(teddy);
  for (auto& x : teddy.vertices) x *= scale;
  whole.push_back(fingerprint_surface(teddy, p));
  ASSERT_EQ(whole.size(), 3u);

  int extra = 0;
  for (std::size_t i = 0; i < whole.size(); ++i)
    for (std::size_t j = i + 1; j < whole.size(); ++j) {
      const Fingerprint a = compact_form(whole[i]), b = compact_form(whole[j]);
      const ResemblanceEstimate full_estimate = estimate_resemblance(whole[i], whole[j]);
      const ResemblanceEstimate compact_estimate = estimate_resemblance(a, b);
      // Every agreement of whole keys is one of compact keys; more only by 2^-16 chance.
      EXPECT_GE(compact_estimate.matches, full_estimate.matches);
      extra += compact_estimate.matches - full_estimate.matches;
      // Locations quantised and stored: the verified share and motion do not move.
      Fingerprint a_stored = a, b_stored = b;
      decode_locations(encode_locations(a.entries), a_stored.entries, "a");
      decode_locations(encode_locations(b.entries), b_stored.entries, "b");
      const VerifiedOverlap v = verify_overlap(whole[i], whole[j]);
      const VerifiedOverlap w = verify_overlap(a_stored, b_stored);
      EXPECT_NEAR(w.verified, v.verified, 0.003) << i << " " << j;
      if (v.inliers >= 5) {
        const Eigen::Matrix3d d =
            v.a_to_b.topLeftCorner<3, 3>().transpose() * w.a_to_b.topLeftCorner<3, 3>();
        EXPECT_LT(fixtures::rotation_degrees(d), 0.5) << i << " " << j;
      }
    }
  EXPECT_LE(extra, 3);  // expected about 3 x 1000 x 2^-16 = 0.05
}

TEST(CompactFingerprint, IsNeverComparedWithOrTurnedBackIntoAWholeFingerprint) {
  std::mt19937_64 rng(1);
  FingerprintParams p;
  p.m = 50;
  const Fingerprint whole =
      fixtures::synthetic_fingerprint(p, "a", fixtures::synthetic_keys(rng, 50, nullptr, 0));
  const Fingerprint compact = compact_form(whole);
  try {
    estimate_resemblance(whole, compact);
    FAIL() << "compared 64-bit with 16-bit keys";
  } catch (const IncompatibleError& e) {
    EXPECT_NE(std::string(e.what()).find("key bits 64 vs 16"), std::string::npos) << e.what();
  }
  EXPECT_EQ(estimate_resemblance(compact, compact_form(whole)).matches, 50);
  EXPECT_THROW(in_entry_form(compact, EntryForm::Whole), std::invalid_argument);
}
